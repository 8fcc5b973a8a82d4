// A walk over a DICOM Part 10 file's elements before GDCM sees it (engine/io/dicom_series.cpp).
//
// GDCM believes element lengths: an element claiming 700 MB in a 1 kB file makes it allocate
// and zero 700 MB (in the parser child, but still seconds and memory for nothing). So the
// elements of a Part 10 file ("DICM" at offset 128) are walked (little-endian transfer
// syntaxes, explicit or implicit VR; sequences and items are entered, not skipped) up to Pixel
// Data, and a defined length running past the end of the file makes the file a corrupt DICOM
// image, not something to skip. Pixel Data's own declared length is returned for the pixel
// reader to check. Anything this walk does not understand (no preamble, big endian, deflate,
// garbage) is left to GDCM in the child.
//
// Pure on bytes (the fuzz target fuzz_dicom_walk calls it in process, at full speed, while the
// GDCM path can only be fuzzed through the forked parser).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace af::io {

struct DicomElementWalk {
  bool lengthsFit = true;  // false: an element's defined length runs past the end of the file
  std::string whyNot;      // the element and its claim, when !lengthsFit
  bool pixelDataFound = false;
  uint64_t pixelDataLength = 0;     // as declared (0xffffffff: undefined, encapsulated)
  uint64_t pixelDataRemaining = 0;  // bytes of the file after Pixel Data's element header
};

// head: the first bytes of the file (all of it, or its first 16 MiB); fileBytes: its full size.
DicomElementWalk walkDicomElements(const std::vector<uint8_t>& head, uint64_t fileBytes);

// Reads the first 16 MiB of the file and walks them. An unreadable file walks as "fits": the
// readers report unreadable files themselves.
DicomElementWalk walkDicomFile(const std::string& path);

}  // namespace af::io

// Fluoroscopy frames from and to files: PNG/TIFF sequences (8 or 16 bit, in natural name order)
// and video files through OpenCV's videoio; writers for both (a PNG sequence or an MJPG AVI).
//
// Sequences. A folder's frames are its .png/.tif/.tiff files, ordered by name with digit runs
// compared as numbers ("img2" before "img10", as exported by angiography workstations that do
// not zero-pad). Hidden files (leading '.', e.g. the writers' temporary files) are skipped. The
// frame size is fixed by the first frame; a later frame of another size is an error at next()
// that names both sizes and the file (reading every frame at open would double the I/O).
// Colour frames are converted to grey (Rec. 601 luma).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/frame_source.h"

namespace af::io {

// A folder of .png/.tif/.tiff frames, one such image (a one-frame sequence), or a video file
// (.avi, .mp4, .mkv, ...). framesPerSecond applies to image sequences and to videos whose
// container does not state a rate; it must be in (0, 1000].
Result<std::unique_ptr<FrameSource>> openFrameSource(const std::string& path, double framesPerSecond = 15.0);

// Frame files in natural name order (see above); IoError/InvalidFile when there are none.
Result<std::vector<std::string>> listFrameFiles(const std::string& folder);

class FrameWriter {
 public:
  virtual ~FrameWriter() = default;
  virtual Status write(const Image& frame) = 0;  // 1 channel, values in [0, 1], the writer's size
  virtual Status close() = 0;                    // finishes the file(s); further writes fail
};

// "DIR/" or a path without a video extension: a PNG sequence DIR/frame_00000.png, ... of
// pngBits (8 or 16) per pixel; ".avi": an 8-bit grey MJPG video (lossy: about 1/255 plus JPEG
// error; use PNG where values must round-trip). An abandoned video (no close()) is deleted.
Result<std::unique_ptr<FrameWriter>> createFrameWriter(const std::string& path, int width, int height,
                                                       double framesPerSecond, int pngBits = 16);

}  // namespace af::io

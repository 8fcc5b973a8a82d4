// The DICOM reader's own parsing and geometry on synthetic input, without GDCM or files: the
// element walk (io/dicom_element_walk.h) on hand-made Part 10 bytes and the series layout
// (io/dicom_series_layout.h) on hand-made slice headers, against closed forms.
#include <catch2/catch.hpp>

#include <cstring>

#include "io/dicom_element_walk.h"
#include "io/dicom_series_layout.h"

using namespace af;
using namespace af::io;

namespace {
// Explicit VR little endian: preamble, "DICM", then the given elements.
struct Part10 {
  std::vector<uint8_t> bytes;
  Part10() {
    bytes.reserve(8192);  // push_back only: gcc 12 warns falsely (-Warray-bounds) on inserts here
    for (int i = 0; i < 128; ++i) bytes.push_back(0);
    for (char c : {'D', 'I', 'C', 'M'}) bytes.push_back(uint8_t(c));
  }
  void put16(uint16_t v) {
    bytes.push_back(uint8_t(v));
    bytes.push_back(uint8_t(v >> 8));
  }
  void put32(uint32_t v) {
    put16(uint16_t(v));
    put16(uint16_t(v >> 16));
  }
  void shortElement(uint16_t g, uint16_t e, const char* vr, const std::string& value) {
    put16(g), put16(e), bytes.push_back(uint8_t(vr[0])), bytes.push_back(uint8_t(vr[1])), put16(uint16_t(value.size()));
    for (char c : value) bytes.push_back(uint8_t(c));
  }
  void longElement(uint16_t g, uint16_t e, const char* vr, uint32_t claimed, size_t present) {
    put16(g), put16(e), bytes.push_back(uint8_t(vr[0])), bytes.push_back(uint8_t(vr[1])), put16(0), put32(claimed);
    for (size_t i = 0; i < present; ++i) bytes.push_back(0x55);
  }
};

Part10 withMeta() {
  Part10 f;
  f.shortElement(0x0002, 0x0010, "UI", std::string("1.2.840.10008.1.2.1") + '\0');
  return f;
}

SliceHeader slice(int k, const Vec3& position) {
  SliceHeader s;
  s.path = "/s/IM" + std::to_string(k) + ".dcm";
  s.rows = 4;
  s.columns = 5;
  s.bitsAllocated = 16;
  s.pixelRepresentation = 1;
  s.rowSpacingMm = 0.5;
  s.columnSpacingMm = 0.7;
  s.rowDirection = Vec3(1, 0, 0);
  s.columnDirection = Vec3(0, 1, 0);
  s.positionLps = position;
  return s;
}
}  // namespace

TEST_CASE("The element walk finds lengths that run past the end and Pixel Data's claim", "[io][dicom]") {
  SECTION("an element claiming more than the file holds") {
    Part10 f = withMeta();
    f.longElement(0x0010, 0x0010, "UN", 1000, 10);
    const DicomElementWalk w = walkDicomElements(f.bytes, f.bytes.size());
    CHECK_FALSE(w.lengthsFit);
    CHECK(w.whyNot.find("(0010,0010) claims 1000 bytes") != std::string::npos);
    CHECK(w.whyNot.find("has 10 left") != std::string::npos);
  }
  SECTION("Pixel Data: declared length and what follows its header") {
    Part10 f = withMeta();
    f.shortElement(0x0028, 0x0010, "US", std::string("\x04\x00", 2));
    f.longElement(0x7fe0, 0x0010, "OW", 4096, 100);
    const DicomElementWalk w = walkDicomElements(f.bytes, f.bytes.size());
    CHECK(w.lengthsFit);
    CHECK(w.pixelDataFound);
    CHECK(w.pixelDataLength == 4096);
    CHECK(w.pixelDataRemaining == 100);
    // The same head of a larger file (only the first bytes were read): the claim fits now.
    const DicomElementWalk big = walkDicomElements(f.bytes, f.bytes.size() + 5000);
    CHECK(big.pixelDataRemaining == 5100);
  }
  SECTION("no preamble or big endian: left to GDCM") {
    std::vector<uint8_t> notPart10(300, 0x41);
    CHECK(walkDicomElements(notPart10, notPart10.size()).lengthsFit);
    Part10 f;
    f.shortElement(0x0002, 0x0010, "UI", std::string("1.2.840.10008.1.2.2") + '\0');
    f.longElement(0x0010, 0x0010, "UN", 1000, 10);
    CHECK(walkDicomElements(f.bytes, f.bytes.size()).lengthsFit);
  }
}

TEST_CASE("The series layout sorts slices, measures the step and builds worldFromVoxel", "[io][dicom]") {
  // Three slices given out of order, 2.5 mm apart along +z (LPS).
  std::vector<SliceHeader> slices = {slice(0, Vec3(10, 20, 35)), slice(1, Vec3(10, 20, 30)), slice(2, Vec3(10, 20, 32.5))};
  auto layout = planSeriesLayout("/s", slices);
  REQUIRE(layout.ok());
  CHECK(slices[0].path == "/s/IM1.dcm");
  CHECK(slices[2].path == "/s/IM0.dcm");
  CHECK(layout->dims.x == 5);
  CHECK(layout->dims.y == 4);
  CHECK(layout->dims.z == 3);
  CHECK(layout->type == VoxelType::Int16);
  // RAS = diag(-1, -1, 1) * LPS: voxel (1, 1, 1) is first + 0.7 x + 0.5 y + 2.5 z in LPS.
  const Vec3 p = transformPoint(layout->worldFromVoxel, Vec3(1, 1, 1));
  CHECK(p.x == Approx(-(10 + 0.7)));
  CHECK(p.y == Approx(-(20 + 0.5)));
  CHECK(p.z == Approx(30 + 2.5));
}

TEST_CASE("The series layout names what breaks the grid", "[io][dicom]") {
  auto fails = [](std::vector<SliceHeader> slices, const std::string& fragment) {
    auto layout = planSeriesLayout("/s", slices);
    REQUIRE_FALSE(layout.ok());
    CHECK(layout.error().code == ErrorCode::InvalidFile);
    CHECK(layout.error().message.find(fragment) != std::string::npos);
  };
  fails({slice(0, Vec3(0, 0, 0)), slice(1, Vec3(0, 0, 0))}, "same position");
  fails({slice(0, Vec3(0, 0, 0)), slice(1, Vec3(0, 0, 1)), slice(2, Vec3(0, 0, 3)), slice(3, Vec3(0, 0, 4))},
        "not uniform");
  fails({slice(0, Vec3(0, 0, 0)), slice(1, Vec3(0, 0, 1)), slice(2, Vec3(0.5, 0, 2))}, "off the line");
  std::vector<SliceHeader> rows = {slice(0, Vec3(0, 0, 0)), slice(1, Vec3(0, 0, 1))};
  rows[1].rows = 8;
  fails(rows, "Rows x Columns");
  std::vector<SliceHeader> none;
  CHECK_FALSE(planSeriesLayout("/s", none).ok());
}

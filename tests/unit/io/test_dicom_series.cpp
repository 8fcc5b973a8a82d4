#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "io/dicom_series.h"
#include "support/test_paths.h"
#include "unit/io/dicom_synth.h"

using namespace af;
using test::SynthSlice;

TEST_CASE("DICOM series: sorted by position, spacing from positions, LPS turned into RAS", "[io][dicom]") {
  const std::string dir = test::makeTempDir("dicom-axial");
  SynthSlice base;
  base.rows = 6;
  base.columns = 5;
  base.positionLps = Vec3(-10.0, -20.0, 30.0);
  base.sliceThicknessMm = 9.0;  // deliberately unlike the 2.5 mm step: must not be used
  REQUIRE(test::writeSynthSeries(dir, 4, 2.5, base).ok());
  std::ofstream(dir + "/README.txt") << "not dicom\n";  // skipped with a note

  auto v = io::readDicomSeries(dir);
  INFO((v.ok() ? "" : v.error().message));
  REQUIRE(v.ok());
  CHECK(v->dims() == Dims3{5, 6, 4});
  CHECK(v->type() == VoxelType::UInt16);
  // i along the row direction (+x LPS = -x RAS) spaced by PixelSpacing[1] (0.75),
  // j along the column direction (+y LPS = -y RAS) spaced by PixelSpacing[0] (0.5).
  const Mat4& m = v->worldFromVoxel();
  CHECK(m[0] == Vec4(-0.75, 0, 0, 0));
  CHECK(m[1] == Vec4(0, -0.5, 0, 0));
  CHECK(m[2][2] == Approx(2.5));
  CHECK(m[3] == Vec4(10.0, 20.0, 30.0, 1.0));
  // Slice k holds instance k + 1 (positions were written in shuffled file order).
  for (int k = 0; k < 4; ++k)
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 5; ++c) REQUIRE(v->storedAt(v->index(c, r, k)) == test::rampValue(c, r, k + 1));
}

TEST_CASE("DICOM series: oblique orientation and signed pixels with rescale", "[io][dicom]") {
  const std::string dir = test::makeTempDir("dicom-oblique");
  SynthSlice base;
  const double s = std::sqrt(0.5);
  base.rowDirection = Vec3(s, s, 0.0);
  base.columnDirection = Vec3(0.0, 0.0, -1.0);  // a coronal-ish oblique plane
  base.pixelRepresentation = 1;
  base.writeRescale = true;
  base.rescaleSlope = 0.5;
  base.rescaleIntercept = -1024;
  base.pixels.resize(64);
  for (int p = 0; p < 64; ++p) base.pixels[size_t(p)] = p * 100 - 3000;
  REQUIRE(test::writeSynthSeries(dir, 3, 1.25, base).ok());
  auto v = io::readDicomSeries(dir);
  INFO((v.ok() ? "" : v.error().message));
  REQUIRE(v.ok());
  CHECK(v->type() == VoxelType::Int16);
  CHECK(v->rescaleSlope() == 0.5);
  CHECK(v->rescaleIntercept() == -1024);
  CHECK(v->storedAt(0) == -3000);
  const Vec3 normalLps = glm::cross(base.rowDirection, base.columnDirection);
  const Vec3 kAxis = Vec3(v->worldFromVoxel()[2]);
  CHECK(kAxis.x == Approx(-1.25 * normalLps.x));
  CHECK(kAxis.y == Approx(-1.25 * normalLps.y));
  CHECK(kAxis.z == Approx(1.25 * normalLps.z).margin(1e-12));
  CHECK(orthonormalityError(v->worldFromVoxel() * glm::inverse(Volume::axisAlignedWorldFromVoxel(v->spacingMm(), Vec3(0)))) < 1e-9);
}

TEST_CASE("DICOM series: differing rescale per slice converts to float32 physical values", "[io][dicom]") {
  const std::string dir = test::makeTempDir("dicom-rescale");
  for (int k = 0; k < 3; ++k) {
    SynthSlice s;
    s.instanceNumber = k + 1;
    s.positionLps = Vec3(0, 0, 2.0 * k);
    s.writeRescale = true;
    s.rescaleSlope = 1.0 + k;
    s.rescaleIntercept = 10.0 * k;
    REQUIRE(test::writeSynthSlice(s, dir + "/s" + std::to_string(k) + ".dcm").ok());
  }
  auto v = io::readDicomSeries(dir);
  REQUIRE(v.ok());
  CHECK(v->type() == VoxelType::Float32);
  CHECK(v->rescaleSlope() == 1.0);
  CHECK(v->valueAt(3, 2, 2) == Approx(3.0 * test::rampValue(3, 2, 3) + 20.0));
}

TEST_CASE("DICOM series: 8-bit pixels, single slice, series selection and single files", "[io][dicom]") {
  const std::string dir = test::makeTempDir("dicom-select");
  SynthSlice a;
  a.bitsAllocated = 8;
  a.pixels.assign(64, 200);
  SynthSlice b;
  b.seriesUid = "1.2.3.4.5";
  b.sliceThicknessMm = 3.0;
  REQUIRE(test::writeSynthSeries(dir, 2, 1.0, a).ok());
  REQUIRE(test::writeSynthSlice(b, dir + "/b.dcm").ok());

  auto mixed = io::readDicomSeries(dir);
  REQUIRE_FALSE(mixed.ok());
  CHECK_THAT(mixed.error().message, Catch::Contains("2 DICOM series") && Catch::Contains("1.2.3.4.5 (1 files)") &&
                                        Catch::Contains(a.seriesUid + " (2 files)"));
  auto picked = io::readDicomSeries(dir, a.seriesUid);
  REQUIRE(picked.ok());
  CHECK(picked->type() == VoxelType::UInt8);
  CHECK(picked->storedAt(5) == 200);
  auto single = io::readDicomSeriesOfFile(dir + "/b.dcm");
  INFO((single.ok() ? "" : single.error().message));
  REQUIRE(single.ok());
  CHECK(single->dims() == Dims3{8, 8, 1});
  CHECK(single->spacingMm().z == Approx(3.0));  // one slice: SliceThickness is all there is
  auto none = io::readDicomSeries(dir, "9.9.9");
  REQUIRE_FALSE(none.ok());
  CHECK_THAT(none.error().message, Catch::Contains("no slices of series 9.9.9"));
}

TEST_CASE("DICOM series: a gantry-tilted stack keeps its true slice offsets", "[io][dicom]") {
  const std::string dir = test::makeTempDir("dicom-tilt");
  for (int k = 0; k < 3; ++k) {
    SynthSlice s;
    s.instanceNumber = k + 1;
    s.positionLps = Vec3(0.0, 0.3 * k, 2.0 * k);  // positions drift in y as z advances
    REQUIRE(test::writeSynthSlice(s, dir + "/t" + std::to_string(k) + ".dcm").ok());
  }
  auto v = io::readDicomSeries(dir);
  REQUIRE(v.ok());
  const Vec3 lastCorner = transformPoint(v->worldFromVoxel(), Vec3(0, 0, 2));
  CHECK(lastCorner.y == Approx(-0.6));  // RAS y = -LPS y
  CHECK(lastCorner.z == Approx(4.0));
}

TEST_CASE("DICOM series: an empty folder is an error naming the folder", "[io][dicom]") {
  const std::string dir = test::makeTempDir("dicom-empty");
  auto v = io::readDicomSeries(dir);
  REQUIRE_FALSE(v.ok());
  CHECK_THAT(v.error().message, Catch::Contains(dir) && Catch::Contains("no files"));
}

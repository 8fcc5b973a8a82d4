#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>

#include "io/nifti_reader.h"
#include "io/nifti_writer.h"
#include "support/test_paths.h"
#include "unit/io/nifti_fixture.h"

using namespace af;
namespace fs = std::filesystem;

namespace {

// A small oblique volume whose matrix entries are exact in float32, so the sform round-trips
// bit-exactly; every voxel gets a distinct value that exercises the type's range.
Volume makeVolume(VoxelType type, double slope = 1.0, double intercept = 0.0) {
  Mat4 m(1.0);
  m[0] = Vec4(0.0, 0.75, 0.0, 0.0);   // voxel x -> world +y
  m[1] = Vec4(-0.5, 0.0, 0.0, 0.0);   // voxel y -> world -x
  m[2] = Vec4(0.0, 0.0, 2.0, 0.0);
  m[3] = Vec4(10.5, -20.25, 30.125, 1.0);
  auto v = Volume::create(Dims3{5, 4, 3}, type, m, slope, intercept);
  REQUIRE(v.ok());
  for (int64_t i = 0; i < v->voxelCount(); ++i) {
    double stored = double(i * 37 % 251);
    if (type == VoxelType::Int16) stored = double(i * 997 % 60000) - 30000.0;
    if (type == VoxelType::UInt16) stored = double(i * 997 % 65536);
    if (type == VoxelType::Float32) stored = double(i) * 0.37 - 7.0;
    v->setStored(i, stored);
  }
  return std::move(v).value();
}

void requireSame(const Volume& a, const Volume& b) {
  REQUIRE(a.dims() == b.dims());
  REQUIRE(a.type() == b.type());
  REQUIRE(a.bytes() == b.bytes());  // bit-exact voxels
  REQUIRE(a.rescaleSlope() == b.rescaleSlope());
  REQUIRE(a.rescaleIntercept() == b.rescaleIntercept());
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) REQUIRE(a.worldFromVoxel()[c][r] == b.worldFromVoxel()[c][r]);
}

}  // namespace

TEST_CASE("NIfTI round trip is bit-exact for every voxel type, plain and gzip", "[io][nifti]") {
  const std::string dir = test::makeTempDir("nifti-rt");
  for (VoxelType type : {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Float32}) {
    for (const char* ext : {".nii", ".nii.gz"}) {
      const Volume original = makeVolume(type, 0.5, -1024.0);
      const std::string path = dir + "/v_" + voxelTypeName(type) + ext;
      REQUIRE(io::writeNifti(original, path).ok());
      auto back = io::readNifti(path);
      INFO(path << ": " << (back.ok() ? "" : back.error().message));
      REQUIRE(back.ok());
      requireSame(original, *back);
      auto header = io::readNiftiHeader(path);
      REQUIRE(header.ok());
      CHECK(header->gzipCompressed == (std::string(ext) == ".nii.gz"));
      CHECK(header->worldSource == "sform");
    }
  }
}

TEST_CASE("NIfTI writer stores a qform equal to the sform for a rigid matrix", "[io][nifti]") {
  const std::string dir = test::makeTempDir("nifti-qform");
  const Volume original = makeVolume(VoxelType::Int16);
  const std::string path = dir + "/q.nii";
  REQUIRE(io::writeNifti(original, path).ok());
  // Zero the sform code in place so that the reader falls back to the qform.
  {
    std::FILE* f = std::fopen(path.c_str(), "r+b");
    REQUIRE(f);
    const short zero = 0;
    std::fseek(f, 254, SEEK_SET);  // sform_code
    std::fwrite(&zero, 2, 1, f);
    std::fclose(f);
  }
  auto back = io::readNifti(path);
  REQUIRE(back.ok());
  CHECK(io::readNiftiHeader(path)->worldSource == "qform");
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) CHECK(back->worldFromVoxel()[c][r] == Approx(original.worldFromVoxel()[c][r]).margin(1e-6));
}

TEST_CASE("NIfTI world: sform preferred over qform, qform when sform_code is 0, else pixdim", "[io][nifti]") {
  const std::string dir = test::makeTempDir("nifti-world");
  nifti_1_header h = test::makeN1Header(2, 2, 2, DT_UINT8, 8);
  h.pixdim[1] = 2.0f; h.pixdim[2] = 3.0f; h.pixdim[3] = 4.0f;
  h.qform_code = 1;
  h.qoffset_x = 1.0f; h.qoffset_y = 2.0f; h.qoffset_z = 3.0f;  // identity rotation
  h.sform_code = 2;
  const float srow[3][4] = {{0, -2, 0, 5}, {3, 0, 0, 6}, {0, 0, 4, 7}};
  std::memcpy(h.srow_x, srow[0], 16); std::memcpy(h.srow_y, srow[1], 16); std::memcpy(h.srow_z, srow[2], 16);
  const std::vector<uint8_t> data(8, 7);

  test::writeN1File(dir + "/s.nii", h, data);
  auto s = io::readNifti(dir + "/s.nii");
  REQUIRE(s.ok());
  CHECK(s->worldFromVoxel()[1][0] == -2.0);  // column 1 (voxel y), row 0 (world x)
  CHECK(s->worldFromVoxel()[0][1] == 3.0);
  CHECK(s->worldFromVoxel()[3] == Vec4(5, 6, 7, 1));

  h.sform_code = 0;
  test::writeN1File(dir + "/q.nii", h, data);
  auto q = io::readNifti(dir + "/q.nii");
  REQUIRE(q.ok());
  CHECK(q->worldFromVoxel() == Mat4(Vec4(2, 0, 0, 0), Vec4(0, 3, 0, 0), Vec4(0, 0, 4, 0), Vec4(1, 2, 3, 1)));

  h.qform_code = 0;
  test::writeN1File(dir + "/p.nii", h, data);
  auto p = io::readNifti(dir + "/p.nii");
  REQUIRE(p.ok());
  CHECK(io::readNiftiHeader(dir + "/p.nii")->worldSource == "pixdim");
  CHECK(p->worldFromVoxel() == Volume::axisAlignedWorldFromVoxel(Vec3(2, 3, 4), Vec3(0)));
}

TEST_CASE("NIfTI qform quaternion with qfac -1 flips the third axis", "[io][nifti]") {
  const std::string dir = test::makeTempDir("nifti-qfac");
  nifti_1_header h = test::makeN1Header(2, 2, 2, DT_UINT8, 8);
  h.qform_code = 1;
  // 180 degrees about z: (b, c, d) = (0, 0, 1), a = 0.
  h.quatern_d = 1.0f;
  h.pixdim[0] = -1.0f;
  h.pixdim[1] = 1.5f; h.pixdim[2] = 2.0f; h.pixdim[3] = 2.5f;
  h.qoffset_x = 10.0f;
  test::writeN1File(dir + "/f.nii", h, std::vector<uint8_t>(8, 1));
  auto v = io::readNifti(dir + "/f.nii");
  REQUIRE(v.ok());
  const Mat4& m = v->worldFromVoxel();
  CHECK(m[0][0] == Approx(-1.5));
  CHECK(m[1][1] == Approx(-2.0));
  CHECK(m[2][2] == Approx(-2.5));  // qfac -1 negates the k column
  CHECK(m[3][0] == Approx(10.0));
  CHECK(glm::determinant(Mat3(m)) < 0.0);  // qfac -1 makes the voxel axes left-handed
}

TEST_CASE("NIfTI scl_slope 0 means no scaling; other slopes are kept", "[io][nifti]") {
  const std::string dir = test::makeTempDir("nifti-slope");
  nifti_1_header h = test::makeN1Header(2, 2, 1, DT_INT16, 16);
  h.scl_slope = 0.0f;
  h.scl_inter = 55.0f;  // ignored with slope 0, as the standard says
  test::writeN1File(dir + "/z.nii", h, test::bytesOf(std::vector<int16_t>{1, 2, 3, 4}));
  auto z = io::readNifti(dir + "/z.nii");
  REQUIRE(z.ok());
  CHECK(z->rescaleSlope() == 1.0);
  CHECK(z->rescaleIntercept() == 0.0);
  CHECK(z->valueAt(1, 1, 0) == 4.0);
  h.scl_slope = 2.5f;
  h.scl_inter = -3.0f;
  test::writeN1File(dir + "/s.nii", h, test::bytesOf(std::vector<int16_t>{1, 2, 3, 4}));
  auto s = io::readNifti(dir + "/s.nii");
  REQUIRE(s.ok());
  CHECK(s->valueAt(1, 1, 0) == 4 * 2.5 - 3.0);
}

TEST_CASE("NIfTI converts int8, int32, uint32 and float64 and documents float32 rounding", "[io][nifti]") {
  const std::string dir = test::makeTempDir("nifti-convert");
  SECTION("int8 widens to int16 exactly") {
    test::writeN1File(dir + "/i8.nii", test::makeN1Header(4, 1, 1, DT_INT8, 8),
                      test::bytesOf(std::vector<int8_t>{-128, -1, 0, 127}));
    auto v = io::readNifti(dir + "/i8.nii");
    REQUIRE(v.ok());
    CHECK(v->type() == VoxelType::Int16);
    CHECK(v->storedAt(0) == -128);
    CHECK(v->storedAt(3) == 127);
  }
  SECTION("int32 and uint32 become float32, rounding above 2^24") {
    test::writeN1File(dir + "/i32.nii", test::makeN1Header(3, 1, 1, DT_INT32, 32),
                      test::bytesOf(std::vector<int32_t>{-5, 16777216, 16777217}));
    auto v = io::readNifti(dir + "/i32.nii");
    REQUIRE(v.ok());
    CHECK(v->type() == VoxelType::Float32);
    CHECK(v->storedAt(0) == -5.0);
    CHECK(v->storedAt(2) == 16777216.0);  // 2^24 + 1 is not a float32
    test::writeN1File(dir + "/u32.nii", test::makeN1Header(1, 1, 1, DT_UINT32, 32),
                      test::bytesOf(std::vector<uint32_t>{4000000000u}));
    auto u = io::readNifti(dir + "/u32.nii");
    REQUIRE(u.ok());
    CHECK(u->storedAt(0) == Approx(4e9));
  }
  SECTION("float64 becomes float32; out-of-range values are an error") {
    test::writeN1File(dir + "/f64.nii", test::makeN1Header(2, 1, 1, DT_FLOAT64, 64),
                      test::bytesOf(std::vector<double>{0.1, -2.5}));
    auto v = io::readNifti(dir + "/f64.nii");
    REQUIRE(v.ok());
    CHECK(v->storedAt(0) == double(0.1f));
    CHECK(v->storedAt(1) == -2.5);
    test::writeN1File(dir + "/big.nii", test::makeN1Header(1, 1, 1, DT_FLOAT64, 64),
                      test::bytesOf(std::vector<double>{1e300}));
    auto big = io::readNifti(dir + "/big.nii");
    REQUIRE_FALSE(big.ok());
    CHECK_THAT(big.error().message, Catch::Contains("float32 range"));
  }
}

TEST_CASE("NIfTI reads big-endian files and skips header extensions", "[io][nifti]") {
  const std::string dir = test::makeTempDir("nifti-endian");
  nifti_1_header h = test::makeN1Header(3, 1, 1, DT_UINT16, 16);
  h.sform_code = 1;
  h.srow_x[0] = 1; h.srow_y[1] = 1; h.srow_z[2] = 1; h.srow_x[3] = -7.5f;
  const std::vector<uint16_t> values{1, 258, 65535};
  test::writeN1File(dir + "/be.nii.gz", h, test::bytesOf(values), /*swap=*/true, {}, 2);
  auto be = io::readNifti(dir + "/be.nii.gz");
  REQUIRE(be.ok());
  CHECK(io::readNiftiHeader(dir + "/be.nii.gz")->byteSwapped);
  CHECK(be->storedAt(1) == 258);
  CHECK(be->storedAt(2) == 65535);
  CHECK(be->worldFromVoxel()[3][0] == -7.5);

  // An extension whose esize field claims 1 GiB: never parsed, only skipped by vox_offset.
  std::vector<uint8_t> ext(16, 0);
  const int32_t esize = 1 << 30, ecode = 6;
  std::memcpy(ext.data(), &esize, 4);
  std::memcpy(ext.data() + 4, &ecode, 4);
  test::writeN1File(dir + "/ext.nii", h, test::bytesOf(values), false, ext);
  auto withExt = io::readNifti(dir + "/ext.nii");
  REQUIRE(withExt.ok());
  CHECK(withExt->storedAt(1) == 258);
}

TEST_CASE("NIfTI-2 files read with 64-bit header fields", "[io][nifti]") {
  const std::string dir = test::makeTempDir("nifti2");
  nifti_2_header h = test::makeN2Header(3, 2, 1, DT_FLOAT32, 32);
  h.sform_code = 1;
  h.srow_x[0] = 0.123456789012345;  // NIfTI-2 keeps double precision
  h.srow_y[1] = 2.0;
  h.srow_z[2] = 3.0;
  h.scl_slope = 1.0;
  const std::vector<float> values{1, 2, 3, 4, 5, std::numeric_limits<float>::quiet_NaN()};
  test::writeN2File(dir + "/v2.nii.gz", h, test::bytesOf(values));
  auto v = io::readNifti(dir + "/v2.nii.gz");
  INFO((v.ok() ? "" : v.error().message));
  REQUIRE(v.ok());
  CHECK(io::readNiftiHeader(dir + "/v2.nii.gz")->version == 2);
  CHECK(v->dims() == Dims3{3, 2, 1});
  CHECK(v->worldFromVoxel()[0][0] == 0.123456789012345);
  CHECK(v->storedAt(4) == 5.0);
  CHECK(v->hasNonFinite());
}

TEST_CASE("NIfTI 2-D images load as one slice; 4-D files are refused", "[io][nifti]") {
  const std::string dir = test::makeTempDir("nifti-dims");
  nifti_1_header h = test::makeN1Header(3, 2, 1, DT_UINT8, 8);
  h.dim[0] = 2;
  h.dim[3] = 0;  // beyond dim[0]: ignored
  test::writeN1File(dir + "/2d.nii", h, std::vector<uint8_t>(6, 9));
  auto v = io::readNifti(dir + "/2d.nii");
  REQUIRE(v.ok());
  CHECK(v->dims() == Dims3{3, 2, 1});
  h = test::makeN1Header(3, 2, 1, DT_UINT8, 8);
  h.dim[0] = 4;
  h.dim[4] = 3;
  test::writeN1File(dir + "/4d.nii", h, std::vector<uint8_t>(18, 9));
  auto four = io::readNifti(dir + "/4d.nii");
  REQUIRE_FALSE(four.ok());
  CHECK(four.error().code == ErrorCode::Unsupported);
  CHECK_THAT(four.error().message, Catch::Contains("dim[4] is 3") && Catch::Contains("4d.nii"));
}

TEST_CASE("NIfTI writer is atomic: a failed write leaves no file behind", "[io][nifti]") {
  const std::string dir = test::makeTempDir("nifti-atomic");
  const Volume v = makeVolume(VoxelType::UInt8);
  CHECK_FALSE(io::writeNifti(v, dir + "/missing_folder/x.nii").ok());
  CHECK_FALSE(io::writeNifti(v, dir + "/wrong.ext").ok());
  REQUIRE(io::writeNifti(v, dir + "/ok.nii.gz").ok());
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    CHECK(e.path().filename() == "ok.nii.gz");  // no temporary left over
  }
  CHECK(files == 1);
}

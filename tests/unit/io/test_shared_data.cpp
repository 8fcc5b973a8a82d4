// Real volumes from ../shared/data (tag [shared_data]; the ctest entry io_shared_data skips
// with exit 77 when the folder is missing).
//
// Expected numbers were computed independently with python3-nibabel 5.0.0 / numpy 1.24 on
// Debian 12:  img = nibabel.load(f); img.affine (sform, since all these files have
// sform_code > 0); header fields through nibabel.Nifti1Header.from_fileobj(gzip.open(f));
// stored voxels through np.asanyarray(img.dataobj.get_unscaled()) (sum, max, one voxel).
// The DICOM sums come from the last 819200 bytes (the uncompressed Pixel Data) of each file,
// read with numpy as little-endian uint16.
#include <catch2/catch.hpp>

#include <zlib.h>

#include <fstream>

#include "io/nifti_reader.h"
#include "io/volume_reader.h"
#include "support/test_paths.h"

using namespace af;

namespace {

struct Expected {
  const char* file;
  Dims3 dims;
  double slope;
  RowMajor4 affine;
  double storedSum;
  double storedMax;
  int64_t probe[3];
  double probeValue;
};

double storedSum(const Volume& v) {
  double s = 0.0;
  for (int64_t i = 0; i < v.voxelCount(); ++i) s += v.storedAt(i);
  return s;
}

const RowMajor4 kStrokeAffine = {{{0.9935920238494873, 0.016005039215087891, 0.11188727617263794, -64.898239135742188},
                                  {-0.049704909324645996, 0.95093667507171631, 0.30536687374114990, -110.43114471435547},
                                  {-0.10151028633117676, -0.30897140502929688, 0.94563859701156616, -27.925539016723633},
                                  {0.0, 0.0, 0.0, 1.0}}};

std::vector<char> gunzip(const std::string& path) {
  std::vector<char> out;
  gzFile f = gzopen(path.c_str(), "rb");
  REQUIRE(f);
  char buf[1 << 16];
  int n;
  while ((n = gzread(f, buf, sizeof buf)) > 0) out.insert(out.end(), buf, buf + n);
  gzclose(f);
  return out;
}

}  // namespace

TEST_CASE("shared stroke_T1 qform (sform switched off) matches nibabel's get_qform()", "[io][shared_data]") {
  AF_REQUIRE_SHARED_DATA();
  // An oblique quaternion (b, c, d = -0.1557, 0.0541, -0.0167) from a real scanner: checks the
  // qform path (libnifti's quaternion maths) against nibabel's independent implementation.
  std::vector<char> bytes = gunzip(test::sharedDataFile("stroke_T1.nii.gz"));
  REQUIRE(bytes.size() > 352);
  bytes[254] = 0;  // sform_code (int16 at byte 254) := 0
  bytes[255] = 0;
  const std::string path = test::makeTempDir("stroke-qform") + "/t1_qform.nii";
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  auto v = io::readNifti(path);
  REQUIRE(v.ok());
  REQUIRE(io::readNiftiHeader(path)->worldSource == "qform");
  const RowMajor4 nibabelQform = {{{0.99359200888417776, 0.016005020391021512, 0.11188726113274432, -64.898239135742188},
                                   {-0.049704928692315610, 0.95093665010237183, 0.30536684095653049, -110.43114471435547},
                                   {-0.10151029477445010, -0.30897140128879591, 0.94563858489406094, -27.925539016723633},
                                   {0.0, 0.0, 0.0, 1.0}}};
  const RowMajor4 got = toRowMajor(v->worldFromVoxel());
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) CHECK(got[r][c] == Approx(nibabelQform[r][c]).margin(1e-9));
}

TEST_CASE("shared NIfTI volumes read with nibabel's dims, affine, scaling and voxels", "[io][shared_data]") {
  AF_REQUIRE_SHARED_DATA();
  const std::vector<Expected> expected = {
      {"avm_angio.nii.gz", {337, 319, 154}, 2.208627462387085,
       {{{0.5468999743461609, 0, 0, -73.39768981933594}, {0, 0.5468999743461609, 0, -69.69419860839844},
         {0, 0, 1, -64.11000061035156}, {0, 0, 0, 1}}},
       37963473.0, 255.0, {100, 100, 70}, 0.0},
      {"stroke_T1.nii.gz", {124, 160, 140}, 1.0, kStrokeAffine, 123430146.0, 252.0, {100, 100, 70}, 55.0},
      {"stroke_T2.nii.gz", {124, 160, 140}, 2.007843255996704, kStrokeAffine, 80212795.0, 251.0, {100, 100, 70}, 94.0},
      {"stroke_FLAIR.nii.gz", {124, 160, 140}, 1.0, kStrokeAffine, 115231646.0, 255.0, {100, 100, 70}, 88.0},
      {"head_mr.nii.gz", {160, 232, 160}, 2.007843255996704,
       {{{1, 0, 0, -388.260009765625}, {0, 0.8984370231628418, 0, -81.11995697021484},
         {0, 0, 0.8984370231628418, 405.4209899902344}, {0, 0, 0, 1}}},
       330743732.0, 255.0, {100, 100, 70}, 71.0},
  };
  for (const Expected& e : expected) {
    const std::string path = test::sharedDataFile(e.file);
    INFO(path);
    auto v = io::readVolume(path);
    INFO((v.ok() ? "" : v.error().message));
    REQUIRE(v.ok());
    CHECK(v->dims() == e.dims);
    CHECK(v->type() == VoxelType::UInt8);
    CHECK(v->rescaleSlope() == e.slope);  // float32 header value widened exactly
    CHECK(v->rescaleIntercept() == 0.0);
    const RowMajor4 got = toRowMajor(v->worldFromVoxel());
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) CHECK(got[r][c] == e.affine[r][c]);  // sform floats: exact
    CHECK(storedSum(*v) == e.storedSum);
    CHECK(v->storedRange().max == e.storedMax);
    CHECK(v->storedAt(v->index(e.probe[0], e.probe[1], e.probe[2])) == e.probeValue);
  }
}

TEST_CASE("shared volumes: documented spacing, AVM physical range, stroke grids identical", "[io][shared_data]") {
  AF_REQUIRE_SHARED_DATA();
  auto avm = io::readVolume(test::sharedDataFile("avm_angio.nii.gz"));
  REQUIRE(avm.ok());
  CHECK(avm->spacingMm().x == Approx(0.547).epsilon(1e-3));
  CHECK(avm->spacingMm().z == Approx(1.0));
  CHECK(avm->valueRange().max == Approx(563.2).epsilon(1e-6));  // README: "values up to ~563"
  const nlohmann::json info = io::volumeInfoJson(*avm);
  CHECK(info["voxel_type"] == "uint8");
  CHECK(info["value_range"]["max"].get<double>() == Approx(563.2).epsilon(1e-6));

  auto t1 = io::readVolume(test::sharedDataFile("stroke_T1.nii.gz"));
  auto t2 = io::readVolume(test::sharedDataFile("stroke_T2.nii.gz"));
  auto flair = io::readVolume(test::sharedDataFile("stroke_FLAIR.nii.gz"));
  REQUIRE((t1.ok() && t2.ok() && flair.ok()));
  CHECK(t1->worldFromVoxel() == t2->worldFromVoxel());
  CHECK(t1->worldFromVoxel() == flair->worldFromVoxel());
  CHECK(t1->spacingMm().x == Approx(1.0).epsilon(1e-6));
  CHECK(orthonormalityError(t1->worldFromVoxel()) < 1e-6);  // oblique but rigid

  auto head = io::readVolume(test::sharedDataFile("head_mr.nii.gz"));
  REQUIRE(head.ok());
  CHECK(head->spacingMm().y == Approx(0.898437).epsilon(1e-6));
}

TEST_CASE("shared DICOM MR series reads as 640 x 640 x 44 at 0.625 x 0.625 x 2.5 mm in RAS", "[io][shared_data]") {
  AF_REQUIRE_SHARED_DATA();
  const std::string dir = test::sharedDataFile("dicom_mr_series");
  auto v = io::readVolume(dir);
  INFO((v.ok() ? "" : v.error().message));
  REQUIRE(v.ok());
  CHECK(v->dims() == Dims3{640, 640, 44});
  CHECK(v->type() == VoxelType::UInt16);
  CHECK(v->spacingMm().x == Approx(0.625));
  CHECK(v->spacingMm().y == Approx(0.625));
  CHECK(v->spacingMm().z == Approx(2.5).epsilon(1e-6));
  // LPS IPP of slice 1 is (-156.416, -200.0, -17.120); IOP rows +x, columns +y (LPS).
  // RAS: x = -LPS x, y = -LPS y, so the voxel x and y axes point to -x and -y.
  const Vec3 first = transformPoint(v->worldFromVoxel(), Vec3(0, 0, 0));
  const Vec3 last = transformPoint(v->worldFromVoxel(), Vec3(0, 0, 43));
  CHECK(first.x == Approx(156.4164658003));
  CHECK(first.y == Approx(199.99999995898));
  CHECK(first.z == Approx(-17.120460510254));
  CHECK(last.z == Approx(90.379539489746));
  Vec3 lo, hi;
  v->worldBounds(lo, hi);
  CHECK(lo.x == Approx(156.4164658003 - 639.5 * 0.625).margin(1e-4));
  CHECK(hi.x == Approx(156.4164658003 + 0.3125).margin(1e-4));
  CHECK(lo.y == Approx(199.99999995898 - 639.5 * 0.625).margin(1e-4));
  CHECK(hi.y == Approx(200.3125).margin(1e-4));
  CHECK(lo.z == Approx(-17.120460510254 - 1.25).margin(1e-4));
  CHECK(hi.z == Approx(90.379539489746 + 1.25).margin(1e-4));
  // Voxels: the sum of every stored value, and one pixel of slice 10 (instance 10, row 320, column 300).
  CHECK(storedSum(*v) == 1083119813.0);
  CHECK(v->storedRange().max == 2420.0);
  CHECK(v->storedAt(v->index(300, 320, 9)) == 223.0);
  CHECK(v->storedAt(v->index(500, 100, 9)) == 7.0);
  // A single file names its series; here that is the same 44 slices.
  auto one = io::readVolume(dir + "/IM-0001-0007.dcm");
  REQUIRE(one.ok());
  CHECK(one->dims() == Dims3{640, 640, 44});
}

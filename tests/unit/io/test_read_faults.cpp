// Injected read failures (core/read_faults.h) walked through every read of every file reader
// in engine/io: each must come back as an IoError naming the file, never a crash, a partial
// volume or a wrong message; and the reader works again right after.
#include <catch2/catch.hpp>

#include <fstream>

#include "io/dicom_series.h"
#include "io/frame_files.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "io/nifti_writer.h"
#include "io/raw_volume.h"
#include "io/transform_json.h"
#include "io/volume_reader.h"
#include "support/read_fault_walk.h"
#include "support/test_paths.h"
#include "unit/io/dicom_synth.h"

using namespace af;

namespace {
Volume smallVolume() {
  Volume v = Volume::create({9, 7, 5}, VoxelType::Int16, Volume::axisAlignedWorldFromVoxel({0.5, 0.6, 0.7}, {1, 2, 3})).value();
  for (int64_t i = 0; i < v.voxelCount(); ++i) v.setStored(i, double(i % 97) - 20.0);
  return v;
}
}  // namespace

TEST_CASE("read faults: every volume reader reports each failed read as an IoError", "[io][faults]") {
  const std::string dir = test::makeTempDir("read-faults");
  const Volume v = smallVolume();
  for (const char* name : {"v.nii", "v.nii.gz"}) {
    REQUIRE(io::writeNifti(v, dir + "/" + name).ok());
    test::walkReadFaults(name, dir + "/" + name, [&] { return io::readVolume(dir + "/" + name); });
  }
  REQUIRE(io::writeRawVolume(v, dir + "/v.json").ok());
  test::walkReadFaults("raw + sidecar", dir + "/v", [&] { return io::readVolume(dir + "/v.json"); });

  const std::string dicom = test::makeTempDir("read-faults-dicom");
  for (int k = 0; k < 3; ++k) {
    test::SynthSlice s;
    s.instanceNumber = k + 1;
    s.positionLps = Vec3(0, 0, 2.0 * k);
    REQUIRE(test::writeSynthSlice(s, dicom + "/s" + std::to_string(k) + ".dcm").ok());
  }
  test::walkReadFaults("DICOM series (forked parser)", dicom, [&] { return io::readDicomSeries(dicom); });
  test::walkReadFaults("DICOM series of a file", dicom, [&] { return io::readDicomSeriesOfFile(dicom + "/s1.dcm"); });
}

TEST_CASE("read faults: transform, mesh, image and frame-source readers report failed reads", "[io][faults]") {
  const std::string dir = test::makeTempDir("read-faults-misc");
  std::ofstream(dir + "/t.json") << R"({"moving_from_fixed": [[1,0,0,1],[0,1,0,2],[0,0,1,3],[0,0,0,1]]})";
  test::walkReadFaults("transform", dir + "/t.json", [&] { return io::readTransformFile(dir + "/t.json", true); });

  Mesh m;
  m.positionsMm = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  REQUIRE(io::writeMesh(m, dir + "/m.ply").ok());
  test::walkReadFaults("PLY", dir + "/m.ply", [&] { return io::readPly(dir + "/m.ply"); });

  Image frame(16, 12);
  for (size_t i = 0; i < frame.pixels.size(); ++i) frame.pixels[i] = float(i % 16) / 15.0f;
  REQUIRE(io::writePng(frame, dir + "/f.png", {0, 1}).ok());
  test::walkReadFaults("PNG frame", dir + "/f.png", [&] { return io::readImage(dir + "/f.png"); });
  test::walkReadFaults("frame source", dir + "/f.png", [&]() -> Result<int> {
    AF_ASSIGN(auto source, io::openFrameSource(dir + "/f.png"));
    AF_ASSIGN(auto first, source->next());
    return first ? 1 : 0;
  });
}

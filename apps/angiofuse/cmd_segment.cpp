// angiofuse segment --in VOLUME --out MESH.ply [--lower L --upper U] [--labels LABELS.nii.gz]
//   [--connectivity 6|18|26] [--min-component N] [--smooth ITER] [--max-triangles N] [--threads N]
// Vessel segmentation of a 3DRA volume (seed 000, section 3.1): automatic or given thresholds,
// hysteresis with connectivity, marching cubes on the masked intensity volume, optional Taubin
// smoothing and decimation; the mesh format follows the extension (.ply, .stl, .obj).
#include <chrono>
#include <memory>
#include <optional>

#include "core/timing.h"
#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "apps/cli/cli_values.h"
#include "core/mesh_topology.h"
#include "io/mesh_io.h"
#include "io/volume_reader.h"
#include "segmentation/parallel.h"
#include "segmentation/vessel_pipeline.h"

namespace af::app {

namespace {

struct SegmentArgs {
  std::string in, out, labels;
  std::optional<double> lower, upper;
  int connectivity = 26;
  int64_t minComponent = 0;
  int smooth = 0;
  int64_t maxTriangles = 0;
  int threads = 0;
};

using Clock = std::chrono::steady_clock;

void runSegment(const SegmentArgs& a) {
  const auto start = Clock::now();
  const io::MeshFormat format = unwrap(io::meshFormatFromPath(a.out));
  checkOutputOption("segment", "--out", a.out);
  checkOutputOption("segment", "--labels", a.labels);
  seg::VesselSegmentationOptions o;
  o.lower = a.lower;
  o.upper = a.upper;
  o.connectivity = unwrap(seg::connectivityFromCount(a.connectivity));
  o.minComponentVoxels = a.minComponent;
  o.smoothIterations = a.smooth;
  o.maxTriangles = a.maxTriangles;
  o.threads = a.threads;

  auto t = Clock::now();
  const Volume volume = unwrap(io::readVolume(a.in));
  const double readMs = millisecondsSince(t);
  auto segmented = seg::segmentVessels(volume, o);
  if (!segmented.ok()) throw CommandError("segmenting '" + a.in + "': " + segmented.error().message);
  const seg::VesselSegmentation& s = segmented.value();

  t = Clock::now();
  check(io::writeMesh(s.mesh, a.out, format));
  if (!a.labels.empty()) check(io::writeVolume(s.hysteresis.labels, a.labels));
  const double writeMs = millisecondsSince(t);
  t = Clock::now();
  const MeshTopology topo = analyzeTopology(s.mesh);
  const double topologyMs = millisecondsSince(t);

  nlohmann::json r;
  r["in"] = a.in;
  r["out"] = a.out;
  if (!a.labels.empty()) r["labels"] = a.labels;
  r["lower"] = s.lower;
  r["upper"] = s.upper;
  r["automatic_lower"] = s.automaticLower;
  r["automatic_upper"] = s.automaticUpper;
  if (s.automatic) {
    r["histogram"] = {{"noise_sigma", s.automatic->noiseSigma},
                      {"background", s.automatic->backgroundValue},
                      {"vessel_mode", s.automatic->vesselValue},
                      {"bone_mode", s.automatic->tissueModeFound ? nlohmann::json(s.automatic->tissueValue) : nlohmann::json()}};
  }
  r["connectivity"] = a.connectivity;
  r["vessel_voxels"] = s.hysteresis.vesselVoxels;
  r["seed_voxels"] = s.hysteresis.seedVoxels;
  r["removed_components"] = s.hysteresis.removedComponents;
  r["triangles"] = s.mesh.triangleCount();
  r["vertices"] = s.mesh.vertexCount();
  r["watertight"] = topo.watertight();
  r["consistently_oriented"] = topo.consistentlyOriented();
  r["mesh_components"] = topo.components;
  r["euler_characteristic"] = topo.eulerCharacteristic;
  r["area_mm2"] = surfaceAreaMm2(s.mesh);
  r["volume_mm3"] = enclosedVolumeMm3(s.mesh);
  // `milliseconds` is the segmentation itself (thresholds + hysteresis + mesh + smoothing +
  // decimation); reading, writing and the topology check are reported apart.
  r["milliseconds"] = s.totalMs;
  r["thresholds_ms"] = s.thresholdsMs;
  r["hysteresis_ms"] = s.hysteresisMs;
  r["mesh_ms"] = s.meshMs;
  r["smooth_ms"] = s.smoothMs;
  r["decimate_ms"] = s.decimateMs;
  r["read_ms"] = readMs;
  r["write_ms"] = writeMs;
  r["topology_ms"] = topologyMs;
  r["wall_ms"] = millisecondsSince(start);
  printResult(r);
}

}  // namespace

void registerSegmentCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("segment", "Segment the vessels of a 3DRA volume and write their mesh");
  auto a = std::make_shared<SegmentArgs>();
  cmd->add_option("--in", a->in, "3DRA volume: .nii / .nii.gz, a DICOM series folder, or a raw .json sidecar")->required();
  cmd->add_option("--out", a->out, "mesh file: .ply (binary), .stl (binary) or .obj")->required();
  cmd->add_option("--lower", a->lower, "lower hysteresis threshold (physical units; default automatic)");
  cmd->add_option("--upper", a->upper, "upper hysteresis threshold (physical units; default automatic)");
  cmd->add_option("--labels", a->labels, "also write the uint8 vessel label volume (.nii / .nii.gz)");
  cmd->add_option("--connectivity", a->connectivity, "voxel connectivity of the hysteresis: 6, 18 or 26")
      ->check(CLI::IsMember({6, 18, 26}));
  cmd->add_option("--min-component", a->minComponent, "remove vessel components smaller than N voxels")
      ->check(inRange(seg::kMinComponentVoxelsRange));
  cmd->add_option("--smooth", a->smooth, "Taubin smoothing iterations (lambda 0.5, mu -0.53)")
      ->check(inRange(seg::kSmoothIterationsRange));
  cmd->add_option("--max-triangles", a->maxTriangles, "decimate to at most N triangles (quadric edge collapse)")
      ->check(inRange(seg::kMaxTrianglesRange));
  cmd->add_option("--threads", a->threads, "worker threads (0: all cores)")->check(inRange(seg::kWorkerThreadsRange));
  cmd->callback([a] { runSegment(*a); });
}

}  // namespace af::app

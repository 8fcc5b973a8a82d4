// angiofuse analyze --in VOLUME --out REPORT.json [--mesh MESH.ply] [--centrelines LINES.json]
//   [--aneurysm-seed X Y Z] [--threads N]
// Vessel analysis of a 3DRA volume (issue 14): the wall at the half-maximum, the centreline
// graph, diameters in the normal plane, stenoses (NASCET) and saccular aneurysms. REPORT.json
// follows engine/analysis/report_json.h, LINES.json engine/analysis/centreline_json.h (the
// angioscopy fly-through reads it), MESH the wall mesh (.ply, .stl or .obj by extension).
// Every output is written to a temporary beside its target and renamed only when all of them
// are complete, so a failure leaves none of them behind.
#include <chrono>
#include <memory>
#include <optional>

#include "analysis/centreline_json.h"
#include "analysis/report_json.h"
#include "analysis/vessel_analysis.h"
#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "apps/cli/cli_values.h"
#include "core/timing.h"
#include "geometry/carm_pose.h"
#include "io/mesh_io.h"
#include "io/output_file.h"
#include "io/volume_reader.h"
#include "segmentation/parallel.h"

namespace af::app {

namespace {

struct AnalyzeArgs {
  std::string in, out, mesh, centrelines;
  std::vector<double> seed;
  int threads = 0;
};

using Clock = std::chrono::steady_clock;

void runAnalyze(const AnalyzeArgs& a) {
  const auto start = Clock::now();
  checkOutputOption("analyze", "--out", a.out);
  checkOutputOption("analyze", "--mesh", a.mesh);
  checkOutputOption("analyze", "--centrelines", a.centrelines);
  std::optional<io::MeshFormat> meshFormat;
  if (!a.mesh.empty()) meshFormat = unwrap(io::meshFormatFromPath(a.mesh));
  analysis::VesselAnalysisOptions o;
  o.threads = a.threads;
  if (!a.seed.empty()) o.aneurysmSeedMm = Vec3(a.seed[0], a.seed[1], a.seed[2]);

  auto t = Clock::now();
  const Volume volume = unwrap(io::readVolume(a.in));
  const double readMs = millisecondsSince(t);
  auto analysed = analysis::analyzeVessels(volume, o);
  if (!analysed.ok()) throw CommandError("analysing '" + a.in + "': " + analysed.error().message);
  const analysis::VesselAnalysis& r = analysed.value();

  t = Clock::now();
  const nlohmann::json report = analysis::reportJson(r);
  std::vector<io::OutputFile> pending;
  auto stage = [&](const std::string& path, const std::string& bytes) {
    io::OutputFile file = unwrap(io::OutputFile::begin(path));
    check(io::writeFileAtomically(file.tempPath(), bytes));
    pending.push_back(std::move(file));
  };
  if (meshFormat) {
    io::OutputFile file = unwrap(io::OutputFile::begin(a.mesh));
    check(io::writeMesh(r.segmentation.mesh, file.tempPath(), *meshFormat));
    pending.push_back(std::move(file));
  }
  if (!a.centrelines.empty()) stage(a.centrelines, analysis::centrelinesJson(r.graph).dump() + "\n");
  stage(a.out, report.dump() + "\n");
  for (io::OutputFile& file : pending) check(file.commit());
  const double writeMs = millisecondsSince(t);

  int branches = 0, ends = 0;
  for (const analysis::CentrelineNode& n : r.graph.nodes) (n.kind == analysis::NodeKind::Branch ? branches : ends)++;
  nlohmann::json s;
  s["in"] = a.in;
  s["out"] = a.out;
  if (!a.mesh.empty()) s["mesh"] = a.mesh;
  if (!a.centrelines.empty()) s["centrelines"] = a.centrelines;
  s["volume_mm3"] = r.volumeMm3;
  s["psf_sigma_mm"] = r.measures.psfSigmaMm;
  s["segments"] = r.graph.segments.size();
  s["branch_points"] = branches;
  s["end_points"] = ends;
  s["stenoses"] = report["stenoses"];
  s["aneurysms"] = report["aneurysms"];
  s["timings_ms"] = report["timings_ms"];
  s["read_ms"] = readMs;
  s["write_ms"] = writeMs;
  s["wall_ms"] = millisecondsSince(start);
  printResult(s);
}

}  // namespace

void registerAnalyzeCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("analyze", "Vessel analysis: centrelines, diameters, stenoses and aneurysms, as JSON");
  auto a = std::make_shared<AnalyzeArgs>();
  cmd->add_option("--in", a->in, "3DRA volume: .nii / .nii.gz, a DICOM series folder, or a raw .json sidecar")->required();
  cmd->add_option("--out", a->out, "report (.json): volume, per-segment diameters, stenoses, aneurysms")->required();
  cmd->add_option("--mesh", a->mesh, "also write the wall mesh (half-maximum): .ply, .stl or .obj");
  cmd->add_option("--centrelines", a->centrelines, "also write the centreline graph (.json, angiofuse-centrelines v1)");
  cmd->add_option("--aneurysm-seed", a->seed, "measure the aneurysm whose sac holds this world point (mm) instead of "
                                              "searching the tree")
      ->expected(3)
      ->check(inRange(geometry::kPositionMmRange));
  cmd->add_option("--threads", a->threads, "worker threads (0: all cores)")->check(inRange(seg::kWorkerThreadsRange));
  cmd->callback([a] { runAnalyze(*a); });
}

}  // namespace af::app

// angiofuse fly: a fly-through along a vessel centreline (seed 002; centrelines from
// `angiofuse analyze --centrelines`): frames of the endoscopic view rendered while the camera
// rides the centreline at a speed the user sets (negative: backwards), written as PNGs into a
// folder that appears only when every frame is written.
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>
#include <vector>

#include "analysis/centreline_json.h"
#include "angioscopy/angioscopy_preset.h"
#include "angioscopy/fly_through.h"
#include "angioscopy/interactive_view.h"
#include "apps/cli/cli_values.h"
#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/endoscope_options.h"
#include "apps/angiofuse/json_output.h"
#include "apps/session/frame_helpers.h"
#include "core/image_resample.h"
#include "core/timing.h"
#include "io/image_io.h"
#include "io/volume_reader.h"
#include "vk/context.h"

namespace af::app {

namespace {

namespace fs = std::filesystem;

constexpr const char* kFlyHelp = R"(Flies the endoscopic camera along a centreline of VOLUME (the file `angiofuse analyze
--centrelines` writes, engine/analysis/centreline_json.h): --segments picks the path (segment ids
joined at shared nodes, default the longest segment); the camera looks along the smoothed tangent
with its up vector carried along the path without spin (engine/angioscopy/fly_through.h) and
advances --speed-mm-per-s / --fps mm per frame (negative speed: from the far end backwards).
Frames are rendered as `endoscope` renders them (angioscopy preset unless --tf, adaptive
sampling, --interactive for zoom rendering) into OUT/frame_NNNNN.png; OUT must not exist or be
empty, and appears only once every frame is written. Prints {"out", "frames", "length_mm",
"segments", "advance_mm_per_frame", "p50_ms", "p95_ms", "device", ...}.)";

struct FlyArgs {
  std::string in, centrelines, out, tf, device;
  std::vector<int> segments;
  double speedMmPerS = 10.0, fps = 15.0, fovDeg = 80.0, lookAheadMm = 1.0;
  int width = 256, height = 256, maxFrames = 100000;
  bool interactive = false;
};

// The polyline of the chosen segments, joined end to end where they share a node.
std::vector<Vec3> pathOf(const analysis::CentrelineGraph& g, const std::vector<int>& ids, const std::string& file) {
  std::vector<int> chosen = ids;
  if (chosen.empty()) {
    double best = -1.0;
    for (const auto& s : g.segments) {
      double length = 0.0;
      for (size_t i = 1; i < s.pointsMm.size(); ++i) length += glm::length(s.pointsMm[i] - s.pointsMm[i - 1]);
      if (length > best) {
        best = length;
        chosen = {s.id};
      }
    }
    if (chosen.empty()) throw CommandError("fly: --centrelines '" + file + "' holds no segment");
  }
  for (const int id : chosen)
    if (id < 0 || size_t(id) >= g.segments.size())
      throw CommandError("fly: --segments: segment " + std::to_string(id) + " is not in '" + file + "' (it has " +
                         std::to_string(g.segments.size()) + ")");
  std::vector<Vec3> path;
  int endNode = -1;
  for (size_t k = 0; k < chosen.size(); ++k) {
    const int id = chosen[k];
    const auto& s = g.segments[size_t(id)];
    std::vector<Vec3> pts = s.pointsMm;
    int from = s.fromNode, to = s.toNode;
    if (k == 0 && chosen.size() > 1) {  // orient the first so that it ends where the second starts
      const auto& next = g.segments[size_t(chosen[1])];
      if (from == next.fromNode || from == next.toNode) {
        std::reverse(pts.begin(), pts.end());
        std::swap(from, to);
      }
    } else if (k > 0) {
      if (from != endNode) {
        if (to != endNode)
          throw CommandError("fly: --segments: segment " + std::to_string(id) + " does not continue segment " +
                             std::to_string(chosen[k - 1]) + " (no shared node)");
        std::reverse(pts.begin(), pts.end());
        std::swap(from, to);
      }
      pts.erase(pts.begin());  // the shared node's point is already in the path
    }
    path.insert(path.end(), pts.begin(), pts.end());
    endNode = to;
  }
  return path;
}

void runFly(const FlyArgs& a) {
  std::error_code ec;  // a folder: an empty one may exist; anything else there is refused
  if (fs::exists(a.out, ec) && !(fs::is_directory(a.out, ec) && fs::is_empty(a.out, ec)))
    throw CommandError("fly: --out '" + a.out + "' exists and is not an empty folder");
  auto volume = io::readVolume(a.in);
  if (!volume.ok()) throw CommandError("fly: --in: " + volume.error().message);
  auto graph = analysis::readCentrelines(a.centrelines);
  if (!graph.ok()) throw CommandError("fly: --centrelines: " + graph.error().message);
  const std::vector<Vec3> path = pathOf(*graph, a.segments, a.centrelines);
  auto fly = angioscopy::FlyThrough::create(path, {0.0, 0.0, 1.0}, a.lookAheadMm);
  if (!fly.ok()) throw CommandError("fly: the centreline path: " + fly.error().message);
  if (a.speedMmPerS == 0.0) throw CommandError("fly: --speed-mm-per-s must not be 0");
  const double advance = a.speedMmPerS / a.fps;
  const int frames = std::min(a.maxFrames, int(std::floor(fly->lengthMm() / std::abs(advance))) + 1);
  if (a.speedMmPerS < 0.0) fly->seek(fly->lengthMm());

  const render::TransferPreset tf = loadAngioscopyTf("fly", a.tf, *volume);
  const render::VolumeRenderSettings s = angioscopy::angioscopySettings(*volume, tf);
  vk::ContextOptions options;
  options.device = a.device;
  auto ctx = vk::Context::create(options);
  if (!ctx.ok()) throw CommandError("fly: " + ctx.error().message);
  auto renderer = unwrap(render::VolumeRenderer::create(**ctx));
  const Status uploaded = renderer->setVolume(*volume);
  if (!uploaded.ok()) throw CommandError("fly: uploading '" + a.in + "': " + uploaded.error().message);
  angioscopy::ZoomPolicy policy;
  policy.targetFrameMs = 1000.0 / a.fps;
  auto view = unwrap(angioscopy::InteractiveView::create(**ctx, *renderer, a.width, a.height, policy));

  // Frames go to a hidden sibling folder, renamed to --out at the end.
  const fs::path target(a.out);
  const fs::path staging = target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(getpid()));
  fs::create_directories(staging, ec);
  if (ec) throw CommandError("fly: cannot create '" + staging.string() + "': " + ec.message());
  std::vector<double> ms;
  try {
    for (int f = 0; f < frames; ++f) {
      const angioscopy::CameraPose pose = f == 0 ? fly->poseAt(fly->position()) : fly->advance(a.speedMmPerS, 1.0 / a.fps);
      geometry::PinholeParams p;
      p.eyeMm = pose.positionMm;
      p.direction = pose.forward;
      p.up = pose.up;
      p.fovDeg = a.fovDeg;
      p.width = a.width;
      p.height = a.height;
      p.nearMm = 0.1;
      const geometry::PinholeCamera camera = unwrap(geometry::PinholeCamera::create(p));
      const auto started = std::chrono::steady_clock::now();
      auto frame = view->renderFrame(camera, s, a.interactive, true);
      if (!frame.ok()) throw CommandError("fly: rendering frame " + std::to_string(f) + ": " + frame.error().message);
      ms.push_back(millisecondsSince(started));
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", f);
      check(io::writePng(firstChannels(frame->rgba, 3), (staging / name).string(), {0.0, 1.0}, 8));
    }
    if (fs::exists(target, ec)) fs::remove(target, ec);  // the empty folder
    fs::rename(staging, target, ec);
    if (ec) throw CommandError("fly: cannot move the frames to '" + a.out + "': " + ec.message());
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  const Percentiles pc = percentiles(ms);
  nlohmann::ordered_json r;
  r["out"] = a.out;
  r["frames"] = frames;
  r["length_mm"] = fly->lengthMm();
  r["segments"] = a.segments;
  r["speed_mm_per_s"] = a.speedMmPerS;
  r["advance_mm_per_frame"] = advance;
  r["width"] = a.width;
  r["height"] = a.height;
  r["tf"] = tf.name;
  r["p50_ms"] = pc.p50;
  r["p95_ms"] = pc.p95;
  r["device"] = (*ctx)->deviceName();
  printResult(nlohmann::json(r));
}

}  // namespace

void registerFlyCommand(CLI::App& app) {
  auto a = std::make_shared<FlyArgs>();
  CLI::App* cmd = app.add_subcommand("fly", "virtual angioscopy fly-through along a vessel centreline, to PNG frames");
  cmd->footer(kFlyHelp);
  cmd->add_option("--in", a->in, "volume (NIfTI, DICOM folder, raw + JSON)")->required();
  cmd->add_option("--centrelines", a->centrelines, "centrelines file (angiofuse analyze --centrelines)")->required();
  cmd->add_option("--out", a->out, "output folder for frame_NNNNN.png (must not exist or be empty)")->required();
  cmd->add_option("--segments", a->segments, "segment ids of the path, joined at shared nodes (default: the longest)");
  cmd->add_option("--speed-mm-per-s", a->speedMmPerS, "speed along the path, mm/s; negative flies backwards (default 10)")
      ->check(inRange(angioscopy::kFlySpeedMmPerSRange));
  cmd->add_option("--fps", a->fps, "frames per second of the flight (default 15)")->check(inRange(angioscopy::kFlyFpsRange));
  cmd->add_option("--max-frames", a->maxFrames, "at most this many frames (default 100000)")->check(inRange(angioscopy::kFlyMaxFramesRange));
  cmd->add_option("--look-ahead-mm", a->lookAheadMm, "the view direction's chord half-length, mm (default 1)")
      ->check(inRange(angioscopy::kLookAheadMmRange));
  cmd->add_option("--fov-deg", a->fovDeg, "vertical field of view, degrees (default 80)")
      ->check(inRange(geometry::kFovDegRange));
  cmd->add_option("--width", a->width, "frame width in pixels (default 256)")->check(inRange(geometry::kCameraPxRange));
  cmd->add_option("--height", a->height, "frame height in pixels (default 256)")->check(inRange(geometry::kCameraPxRange));
  addAngioscopyTfOption(cmd, a->tf);
  cmd->add_flag("--interactive", a->interactive, "zoom rendering at --fps (as the viewer flies)");
  cmd->add_option("--device", a->device, "Vulkan device name substring or index (default: $ANGIOFUSE_DEVICE, GPU, lavapipe)");
  cmd->callback([a]() { runFly(*a); });
}

}  // namespace af::app

// angiofuse vr: volume rendering of a volume by GPU ray casting (every mode of
// render/volume/render_settings.h), from an orbit camera or a C-arm pose, to PNG.
#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/angiofuse/commands.h"
#include "apps/cli/cli_values.h"
#include "apps/angiofuse/json_output.h"
#include "apps/angiofuse/view_options.h"
#include "core/timing.h"
#include "io/image_io.h"
#include "io/volume_reader.h"
#include "render/reference/reference_ray_caster.h"
#include "render/volume/volume_renderer.h"
#include "vk/context.h"

namespace af::app {

namespace {

constexpr const char* kVrHelp = R"(Renders VOLUME by GPU ray casting into an 8-bit RGB PNG. Modes: dvr (emission-absorption
with a transfer function, front to back, early termination), mip / minip (largest / smallest
value), xray (mean value), xraysum (attenuation line integral, bright = little attenuation), cvp
(closest-vessel projection: the first local maximum above --cvp-threshold), iso (first hit of the
--iso surface, also searched between samples at --iso-refine-mm where a surface may lie, refined
by bisection, shaded). Scalar modes show their value through --window.
The camera orbits the volume (--azimuth-deg, --elevation-deg, --fov-deg, --ortho) or is the
C-arm (--carm POSE.json). --frames N renders N frames while the camera turns 1 degree per frame
(as an interacting user would, so no cache hides the work) and reports p50_ms and p95_ms; the
image written is the first. Without --classification or --step-mm, dvr takes the preset's
defaults (the fastest settings at 40 dB or more on that kind of data; "defaults" in the output says
which were applied); iso, with its search between samples on, a 1 mm step. Definitions: engine/render/volume/render_settings.h. Prints
{"out", "mode", "width", "height", "gpu_ms", "total_ms", "samples_taken", "samples_skipped",
"step_mm", "classification", "interpolation", "tf", "device", ...}.)";

struct VrArgs {
  std::string in, out, device;
  CameraArgs camera;
  RenderArgs render;
  int frames = 1;
  bool reference = false;
};

// docs/INPUT_RANGES.md: `vr --frames`.
constexpr InputRange kVrFramesRange{1.0, 100000.0, "frames",
                                    "the camera turns 1 deg a frame: over 270 turns, about an hour at 30 frames/s",
                                    true};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

// The CPU reference in double (render/reference): the ground truth of the error figures.
void runReference(const VrArgs& a, const Volume& volume, const ResolvedRender& resolved,
                  const render::VolumeRenderSettings& settings, const geometry::Camera& camera, int width, int height) {
  if (a.frames != 1) throw CommandError("vr: --reference renders one frame (no --frames)");
  render::reference::ReferenceStats stats;
  const auto started = std::chrono::steady_clock::now();
  auto image = render::reference::referenceVolumeRender(volume, camera, settings, width, height, {}, &stats);
  if (!image.ok()) throw CommandError("vr: --reference: " + image.error().message);
  const double ms = millisecondsSince(started);
  check(io::writePng(displayRgb(*image, settings, resolved.windowGiven), a.out, {0.0, 1.0}, 8));
  nlohmann::ordered_json result;
  result["out"] = a.out;
  result["mode"] = render::compositeModeName(settings.mode);
  result["method"] = "reference";
  result["width"] = width;
  result["height"] = height;
  result["cpu_ms"] = ms;
  result["samples_taken"] = stats.samples;
  result["rays_hit"] = stats.raysHit;
  result["step_mm"] = settings.stepMm;
  result["interpolation"] = render::interpolationName(settings.interpolation);
  if (settings.mode == render::CompositeMode::Dvr) {
    result["classification"] = render::classificationName(settings.classification);
    result["tf"] = resolved.tfName;
    if (!resolved.defaultsApplied.empty()) result["defaults"] = resolved.defaultsApplied;
  }
  result["device"] = "cpu (double precision)";
  printResult(nlohmann::json(result));
}

void runVr(const VrArgs& a) {
  auto volume = io::readVolume(a.in);
  if (!volume.ok()) throw CommandError("vr: --in: " + volume.error().message);
  const ResolvedRender resolved = makeRenderSettings("vr", a.render, *volume);
  render::VolumeRenderSettings settings = resolved.settings;
  auto firstCamera = makeCamera("vr", a.camera, *volume);
  if (settings.depthShading > 0.0) render::setDepthRangeFromVolume(*volume, *firstCamera, settings);
  const int width = a.camera.carm.empty() ? a.camera.width : firstCamera->width();
  const int height = a.camera.carm.empty() ? a.camera.height : firstCamera->height();
  if (a.reference) return runReference(a, *volume, resolved, settings, *firstCamera, width, height);

  vk::ContextOptions options;
  options.device = a.device;
  auto ctx = vk::Context::create(options);
  if (!ctx.ok()) throw CommandError("vr: " + ctx.error().message);
  auto raycaster = unwrap(render::VolumeRenderer::create(**ctx));
  const Status uploaded = raycaster->setVolume(*volume);
  if (!uploaded.ok()) throw CommandError("vr: uploading '" + a.in + "': " + uploaded.error().message);
  render::RenderTarget target = unwrap(render::RenderTarget::create(**ctx, width, height));

  Image first;
  render::VolumeRenderStats firstStats;
  std::vector<double> frameMs;
  uint64_t taken = 0, skipped = 0;
  int boundPausedFrames = 0;
  for (int f = 0; f < a.frames; ++f) {
    const auto camera = f == 0 ? std::move(firstCamera) : makeCamera("vr", a.camera, *volume, double(f));
    const auto started = std::chrono::steady_clock::now();
    auto frame = raycaster->render(*camera, settings, target, f == 0);
    if (!frame.ok()) throw CommandError("vr: rendering '" + a.in + "': " + frame.error().message);
    frameMs.push_back(millisecondsSince(started));
    taken += frame->stats.samplesTaken;
    skipped += frame->stats.samplesSkipped;
    boundPausedFrames += frame->stats.resultBoundPaused ? 1 : 0;
    if (f == 0) {
      first = std::move(frame->rgba);
      firstStats = frame->stats;
    }
  }
  check(io::writePng(displayRgb(first, settings, resolved.windowGiven), a.out, {0.0, 1.0}, 8));

  nlohmann::ordered_json result;
  result["out"] = a.out;
  result["mode"] = render::compositeModeName(settings.mode);
  const bool slicing = settings.method == render::RenderMethod::Slicing;
  result["method"] = slicing ? "slicing" : "raycast";
  result["width"] = width;
  result["height"] = height;
  result["gpu_ms"] = firstStats.gpuMs;
  result["prepare_gpu_ms"] = firstStats.prepareGpuMs;
  result["total_ms"] = firstStats.totalMs;
  if (slicing) {
    result["slices_drawn"] = firstStats.slicesDrawn;
  } else {
    result["samples_taken"] = firstStats.samplesTaken;
    result["samples_skipped"] = firstStats.samplesSkipped;
  }
  result["step_mm"] = settings.stepMm;
  result["interpolation"] = render::interpolationName(settings.interpolation);
  result["skipping"] = settings.emptySpaceSkipping;
  if (settings.mode == render::CompositeMode::Dvr) {
    result["classification"] = render::classificationName(settings.classification);
    result["tf"] = resolved.tfName;
    if (!resolved.defaultsApplied.empty()) result["defaults"] = resolved.defaultsApplied;
    result["shading"] = settings.shading;
    result["early_termination"] = settings.earlyTerminationTransmittance;
  } else if (settings.mode == render::CompositeMode::Iso) {
    result["iso"] = settings.isoValue;
    result["iso_refine_mm"] = settings.isoRefineStepMm;
    if (!resolved.defaultsApplied.empty()) result["defaults"] = resolved.defaultsApplied;
  } else {
    if (settings.mode == render::CompositeMode::Cvp) result["cvp_threshold"] = settings.cvpThreshold;
    // Frames the adaptive result bound ran without skipping (render_settings.h adaptiveResultBound).
    if (settings.mode != render::CompositeMode::XrayAverage && settings.mode != render::CompositeMode::XraySum)
      result["result_bound_paused_frames"] = boundPausedFrames;
    result["window"] = {settings.windowLow, settings.windowHigh};
  }
  if (a.frames > 1) {
    result["frames"] = a.frames;
    result["p50_ms"] = percentile(frameMs, 0.5);
    result["p95_ms"] = percentile(frameMs, 0.95);
    if (!slicing) {
      result["samples_taken_per_frame"] = double(taken) / a.frames;
      result["samples_skipped_per_frame"] = double(skipped) / a.frames;
    }
  }
  result["device"] = (*ctx)->deviceName();
  printResult(nlohmann::json(result));
}

}  // namespace

void registerVrCommand(CLI::App& app) {
  auto a = std::make_shared<VrArgs>();
  CLI::App* cmd = app.add_subcommand("vr", "volume rendering (DVR, MIP, MinIP, X-ray, CVP, iso-surface) of a volume to PNG");
  cmd->footer(kVrHelp);
  cmd->add_option("--in", a->in, "volume (NIfTI, DICOM folder, raw + JSON)")->required();
  cmd->add_option("--out", a->out, "output PNG (8-bit RGB)")->required();
  addCameraOptions(cmd, a->camera);
  addRenderOptions(cmd, a->render);
  cmd->add_option("--frames", a->frames, "render N frames, the camera turning 1 degree per frame (default 1)")
      ->check(inRange(kVrFramesRange));
  cmd->add_flag("--reference", a->reference,
                "render with the CPU reference ray caster in double instead (give a fine --step-mm: the ground truth)");
  cmd->add_option("--device", a->device, "Vulkan device name substring or index (default: $ANGIOFUSE_DEVICE, GPU, lavapipe)");
  cmd->callback([a]() { runVr(*a); });
}

}  // namespace af::app

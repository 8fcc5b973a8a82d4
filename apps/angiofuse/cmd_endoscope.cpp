// angiofuse endoscope: virtual angioscopy (seed 002), the perspective endoscopic DVR of a volume
// from an eye inside a vessel, optionally in stereo, over N frames while the eye advances, with
// zoom rendering, and with a high-quality region; PNG out, JSON summary on stdout.
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "angioscopy/angioscopy_preset.h"
#include "angioscopy/interactive_view.h"
#include "angioscopy/stereo.h"
#include "apps/angiofuse/commands.h"
#include "apps/cli/cli_values.h"
#include "apps/angiofuse/endoscope_options.h"
#include "apps/angiofuse/json_output.h"
#include "apps/session/frame_helpers.h"
#include "core/image_resample.h"
#include "core/timing.h"
#include "io/image_io.h"
#include "io/volume_reader.h"
#include "render/reference/reference_ray_caster.h"
#include "vk/context.h"

namespace af::app {

namespace {

constexpr const char* kEndoscopeHelp = R"(Renders the endoscopic view of VOLUME from --eye along --dir (DESIGN.md, "Cameras") by
perspective DVR, ray cast (default) or texture sliced, into an 8-bit RGB PNG. With no --tf the
volume's angioscopy preset makes the bright lumen transparent and the wall opaque. Adaptive
sampling (--sampling adaptive; the default for slicing) spaces samples in proportion to the
distance beyond --adaptive-near-mm, each sample's opacity corrected for its own thickness. --stereo sbs|anaglyph
renders two off-axis eyes --eye-separation-mm apart converging at --convergence-mm. --frames N
renders N frames while the eye advances 0.2 mm per frame along --dir and reports p50_ms and
p95_ms; with --interactive they are zoom-rendered (reduced resolution enlarged bicubically on the
GPU, the reduction adapting to --target-fps) and the image written is the full-resolution still
frame rendered after the last one (its time: still_ms); otherwise it is the first frame.
--hq-region X Y W H draws a fine-step ray cast (step --hq-step-mm-factor times --step-mm) of that rectangle over the frame.
--reference renders with the CPU reference ray caster in double instead (the ground truth).
Prints {"out", "width", "height", "eye_mm", "dir", "tf", "step_mm", "adaptive", "total_ms",
"gpu_ms", "samples_taken", "device", ...}.)";

struct EndoscopeArgs {
  std::string in, out, device, tf, method = "raycast", stereo, sampling = "auto";
  EndoscopeCameraArgs camera;
  std::vector<double> stepMm, hqRegion;
  double adaptiveNearMm = 10.0, adaptiveMaxStepFactor = 4.0, depthShading = 0.5, eyeSeparationMm = 1.0,
         convergenceMm = 15.0, targetFps = 30.0, hqStepFactor = 0.25;
  int frames = 1;
  bool shading = false, interactive = false, reference = false;
};

constexpr double kAdvanceMmPerFrame = 0.2;
// The endoscope's own options (docs/INPUT_RANGES.md); the others are their modules' ranges.
constexpr InputRange kEndoscopeFramesRange{1.0, 100000.0, "frames",
                                           "the eye advances 0.2 mm a frame: 20 m of vessel, about an hour at 30 "
                                           "frames/s",
                                           true};
constexpr InputRange kAdaptiveMaxStepFactorRange{1.0, 100.0, "",
                                                 "the largest adaptive spacing in ray steps: 1 is uniform sampling"};
constexpr InputRange kHqStepFactorRange{0.01, 1.0, "", "the region's step as a fraction of --step-mm: 1 is the same step"};

render::VolumeRenderSettings makeSettings(const EndoscopeArgs& a, const Volume& volume, const render::TransferPreset& tf) {
  render::VolumeRenderSettings s = angioscopy::angioscopySettings(volume, tf);
  if (!a.stepMm.empty()) s.stepMm = a.stepMm[0];
  s.method = a.method == "slicing" ? render::RenderMethod::Slicing : render::RenderMethod::RayCast;
  // auto: what bench_angioscopy measured fastest at equal error inside a vessel.
  s.adaptive.enabled = a.sampling == "adaptive" || (a.sampling == "auto" && s.method == render::RenderMethod::Slicing);
  s.adaptive.fullResolutionMm = a.adaptiveNearMm;
  s.adaptive.maxStepMm = a.adaptiveMaxStepFactor * s.stepMm;
  s.shading = a.shading;
  s.depthShading = a.depthShading;
  const Status valid = render::validateRenderSettings(s);
  if (!valid.ok()) throw CommandError("endoscope: " + valid.error().message);
  return s;
}

// One frame: the centre eye, or both eyes composed.
struct Eyes {
  std::vector<geometry::PinholeCamera> cameras;
};
Eyes eyesAt(const EndoscopeArgs& a, geometry::PinholeParams p) {
  Eyes e;
  if (a.stereo.empty()) {
    e.cameras.push_back(unwrap(geometry::PinholeCamera::create(p)));
    return e;
  }
  const auto pair = angioscopy::makeStereoPair(p, {a.eyeSeparationMm, a.convergenceMm});
  if (!pair.ok()) throw CommandError("endoscope: --stereo: " + pair.error().message);
  e.cameras.push_back(unwrap(geometry::PinholeCamera::create(pair->left)));
  e.cameras.push_back(unwrap(geometry::PinholeCamera::create(pair->right)));
  return e;
}

Image compose(const EndoscopeArgs& a, std::vector<Image>& images) {
  if (images.size() == 1) return std::move(images[0]);
  auto layout = unwrap(angioscopy::stereoLayoutFromName(a.stereo));
  return unwrap(angioscopy::composeStereo(images[0], images[1], layout));
}

void runReference(const EndoscopeArgs& a, const Volume& volume, const render::VolumeRenderSettings& s,
                  const geometry::PinholeParams& p, const std::string& tfName) {
  if (a.frames != 1 || a.interactive || !a.hqRegion.empty())
    throw CommandError("endoscope: --reference renders one frame (no --frames, --interactive or --hq-region)");
  const auto started = std::chrono::steady_clock::now();
  Eyes eyes = eyesAt(a, p);
  std::vector<Image> images;
  render::reference::ReferenceStats stats;
  for (const auto& cam : eyes.cameras) {
    auto image = render::reference::referenceVolumeRender(volume, cam, s, p.width, p.height, {}, &stats);
    if (!image.ok()) throw CommandError("endoscope: --reference: " + image.error().message);
    images.push_back(std::move(image).value());
  }
  check(io::writePng(firstChannels(compose(a, images), 3), a.out, {0.0, 1.0}, 8));
  nlohmann::ordered_json r;
  r["out"] = a.out;
  r["method"] = "reference";
  r["width"] = p.width;
  r["height"] = p.height;
  r["eye_mm"] = vecJson(p.eyeMm);
  r["tf"] = tfName;
  r["step_mm"] = s.stepMm;
  r["adaptive"] = s.adaptive.enabled;
  r["cpu_ms"] = millisecondsSince(started);
  r["samples_taken"] = stats.samples;
  r["device"] = "cpu (double precision)";
  printResult(nlohmann::json(r));
}

void runEndoscope(const EndoscopeArgs& a) {
  checkOutputOption("endoscope", "--out", a.out);
  if (a.interactive && a.frames < 2) throw CommandError("endoscope: --interactive needs --frames N with N >= 2");
  if (!a.hqRegion.empty() && a.hqRegion.size() != 4) throw CommandError("endoscope: --hq-region needs X Y W H");
  auto volume = io::readVolume(a.in);
  if (!volume.ok()) throw CommandError("endoscope: --in: " + volume.error().message);
  const geometry::PinholeParams start = makeEndoscopeParams("endoscope", a.camera);
  const render::TransferPreset tf = loadAngioscopyTf("endoscope", a.tf, *volume);
  const render::VolumeRenderSettings s = makeSettings(a, *volume, tf);
  if (a.reference) return runReference(a, *volume, s, start, tf.name);

  std::optional<angioscopy::ScreenRect> hq;
  render::VolumeRenderSettings fine = s;
  if (!a.hqRegion.empty()) {
    for (double v : a.hqRegion)
      if (!(v >= 0.0 && v <= double(geometry::kMaxCameraPx) && v == std::floor(v)))
        throw CommandError("endoscope: --hq-region needs whole pixel numbers X Y W H");
    hq = angioscopy::ScreenRect{int(a.hqRegion[0]), int(a.hqRegion[1]), int(a.hqRegion[2]), int(a.hqRegion[3])};
    if (hq->width < 1 || hq->height < 1 || hq->x + hq->width > start.width || hq->y + hq->height > start.height)
      throw CommandError("endoscope: --hq-region must lie inside the " + std::to_string(start.width) + " x " +
                         std::to_string(start.height) + " image");
    if (s.method != render::RenderMethod::RayCast) throw CommandError("endoscope: --hq-region is ray cast (no --method slicing)");
    fine.stepMm = std::max(1e-3, a.hqStepFactor * s.stepMm);
    fine.adaptive.enabled = false;
    fine.earlyTerminationTransmittance = 1e-4;
  }

  vk::ContextOptions options;
  options.device = a.device;
  auto ctx = vk::Context::create(options);
  if (!ctx.ok()) throw CommandError("endoscope: " + ctx.error().message);
  auto renderer = unwrap(render::VolumeRenderer::create(**ctx));
  const Status uploaded = renderer->setVolume(*volume);
  if (!uploaded.ok()) throw CommandError("endoscope: uploading '" + a.in + "': " + uploaded.error().message);
  angioscopy::ZoomPolicy policy;
  policy.targetFrameMs = 1000.0 / a.targetFps;
  // One interactive view per eye (each keeps its own frame and reduced targets).
  const size_t eyeCount = a.stereo.empty() ? 1 : 2;
  std::vector<std::unique_ptr<angioscopy::InteractiveView>> views;
  for (size_t e = 0; e < eyeCount; ++e)
    views.push_back(unwrap(angioscopy::InteractiveView::create(**ctx, *renderer, start.width, start.height, policy)));

  const Vec3 advance = kAdvanceMmPerFrame * glm::normalize(start.direction);
  std::vector<Image> written;
  std::vector<double> frameMs, scales;
  double stillMs = 0.0, firstGpuMs = 0.0, hqMs = 0.0;
  uint64_t firstSamples = 0;
  // One eye's frame; a kept frame is read back, with the high-quality region over it if asked.
  auto renderEye = [&](size_t e, const geometry::PinholeCamera& camera, bool moving, bool keep) {
    auto frame = views[e]->renderFrame(camera, s, moving, keep && !hq);
    if (!frame.ok()) throw CommandError("endoscope: rendering '" + a.in + "': " + frame.error().message);
    if (keep && hq) {
      auto region = views[e]->renderHighQualityRegion(camera, fine, *hq, true);
      if (!region.ok()) throw CommandError("endoscope: --hq-region: " + region.error().message);
      hqMs += region->totalMs;
      frame->rgba = std::move(region->rgba);
    }
    return std::move(frame).value();
  };
  for (int f = 0; f < a.frames; ++f) {
    geometry::PinholeParams p = start;
    p.eyeMm = start.eyeMm + double(f) * advance;
    Eyes eyes = eyesAt(a, p);
    const auto started = std::chrono::steady_clock::now();
    const bool keep = f == 0 && !a.interactive;
    std::vector<Image> images;
    for (size_t e = 0; e < eyeCount; ++e) {
      angioscopy::ViewFrame frame = renderEye(e, eyes.cameras[e], a.interactive, keep);
      if (f == 0) {
        firstGpuMs += frame.stats.gpuMs;
        firstSamples += frame.stats.samplesTaken;
      }
      scales.push_back(frame.scale);
      if (keep) images.push_back(std::move(frame.rgba));
    }
    frameMs.push_back(millisecondsSince(started));
    if (keep) written = std::move(images);
  }
  if (a.interactive) {  // the camera stops: the full-resolution still frame
    geometry::PinholeParams p = start;
    p.eyeMm = start.eyeMm + double(a.frames - 1) * advance;
    Eyes eyes = eyesAt(a, p);
    const auto started = std::chrono::steady_clock::now();
    for (size_t e = 0; e < eyeCount; ++e) written.push_back(renderEye(e, eyes.cameras[e], false, true).rgba);
    stillMs = millisecondsSince(started);
  }
  check(io::writePng(firstChannels(compose(a, written), 3), a.out, {0.0, 1.0}, 8));

  nlohmann::ordered_json r;
  r["out"] = a.out;
  r["method"] = s.method == render::RenderMethod::Slicing ? "slicing" : "raycast";
  r["width"] = a.stereo == "sbs" ? 2 * start.width : start.width;
  r["height"] = start.height;
  r["eye_mm"] = vecJson(start.eyeMm);
  r["dir"] = vecJson(glm::normalize(start.direction));
  r["fov_deg"] = start.fovDeg;
  r["tf"] = tf.name;
  r["step_mm"] = s.stepMm;
  r["adaptive"] = s.adaptive.enabled;
  if (s.adaptive.enabled) {
    r["adaptive_near_mm"] = s.adaptive.fullResolutionMm;
    r["adaptive_max_step_mm"] = s.adaptive.maxStepMm;
  }
  if (!a.stereo.empty()) {
    r["stereo"] = a.stereo;
    r["eye_separation_mm"] = a.eyeSeparationMm;
    r["convergence_mm"] = a.convergenceMm;
  }
  r["total_ms"] = frameMs.front();
  r["gpu_ms"] = firstGpuMs;
  r["samples_taken"] = firstSamples;
  if (hq) {
    r["hq_region"] = {hq->x, hq->y, hq->width, hq->height};
    r["hq_step_mm"] = fine.stepMm;
    r["hq_ms"] = hqMs;
  }
  if (a.frames > 1) {
    const Percentiles pc = percentiles(frameMs);
    r["frames"] = a.frames;
    r["advance_mm_per_frame"] = kAdvanceMmPerFrame;
    r["p50_ms"] = pc.p50;
    r["p95_ms"] = pc.p95;
    double meanScale = 0.0;
    for (double sc : scales) meanScale += sc / double(scales.size());
    r["mean_scale"] = meanScale;
  }
  if (a.interactive) {
    r["interactive"] = true;
    r["target_fps"] = a.targetFps;
    r["still_ms"] = stillMs;
  }
  r["device"] = (*ctx)->deviceName();
  printResult(nlohmann::json(r));
}

}  // namespace

void registerEndoscopeCommand(CLI::App& app) {
  auto a = std::make_shared<EndoscopeArgs>();
  CLI::App* cmd = app.add_subcommand("endoscope", "virtual angioscopy: perspective DVR from an eye inside a vessel, to PNG");
  cmd->footer(kEndoscopeHelp);
  cmd->add_option("--in", a->in, "volume (NIfTI, DICOM folder, raw + JSON)")->required();
  cmd->add_option("--out", a->out, "output PNG (8-bit RGB; --stereo sbs: twice as wide)")->required();
  addEndoscopeCameraOptions(cmd, a->camera, true);
  addAngioscopyTfOption(cmd, a->tf);
  cmd->add_option("--method", a->method, "raycast | slicing (default raycast)")->check(CLI::IsMember({"raycast", "slicing"}));
  cmd->add_option("--step-mm", a->stepMm, "sample spacing near the eye, mm (default: half the smallest voxel spacing)")
      ->expected(1)
      ->check(inRange(render::kRayStepMmRange));
  cmd->add_option("--sampling", a->sampling,
                  "uniform | adaptive (spacing growing with the distance) | auto (default: uniform for raycast, adaptive "
                  "for slicing, the faster at equal error)")
      ->check(CLI::IsMember({"auto", "uniform", "adaptive"}));
  cmd->add_option("--adaptive-near-mm", a->adaptiveNearMm, "adaptive: full resolution up to this distance, mm (default 10)")
      ->check(inRange(render::kAdaptiveFullResolutionMmRange));
  cmd->add_option("--adaptive-max-step", a->adaptiveMaxStepFactor, "adaptive: the largest spacing, in steps (default 4)")
      ->check(inRange(kAdaptiveMaxStepFactorRange));
  cmd->add_flag("--shading", a->shading, "Blinn-Phong shading on gradient normals");
  cmd->add_option("--depth-shading", a->depthShading, "darken with distance by up to this fraction over 60 mm (default 0.5)")
      ->check(inRange(render::kDepthShadingRange));
  cmd->add_option("--stereo", a->stereo, "sbs (side by side) | anaglyph (red-cyan)")->check(CLI::IsMember({"sbs", "anaglyph"}));
  cmd->add_option("--eye-separation-mm", a->eyeSeparationMm, "stereo: eye separation, mm (default 1)")
      ->check(inRange(angioscopy::kEyeSeparationMmRange));
  cmd->add_option("--convergence-mm", a->convergenceMm, "stereo: zero-parallax distance, mm (default 15)")
      ->check(inRange(angioscopy::kConvergenceMmRange));
  cmd->add_option("--frames", a->frames, "render N frames, the eye advancing 0.2 mm per frame along --dir (default 1)")
      ->check(inRange(kEndoscopeFramesRange));
  cmd->add_flag("--interactive", a->interactive, "zoom rendering while moving, then the full-resolution still frame");
  cmd->add_option("--target-fps", a->targetFps, "zoom rendering's target frame rate (default 30)")->check(inRange(angioscopy::kZoomTargetFpsRange));
  cmd->add_option("--hq-region", a->hqRegion, "a high-quality ray-cast rectangle X Y W H (pixels) over the frame")->expected(4);
  cmd->add_option("--hq-step-mm-factor", a->hqStepFactor, "the region's step, as a fraction of --step-mm (default 1/4)")
      ->check(inRange(kHqStepFactorRange));
  cmd->add_flag("--reference", a->reference, "render with the CPU reference ray caster in double instead");
  cmd->add_option("--device", a->device, "Vulkan device name substring or index (default: $ANGIOFUSE_DEVICE, GPU, lavapipe)");
  cmd->callback([a]() { runEndoscope(*a); });
}

}  // namespace af::app

#include "core/timing.h"
#include "fluoro/fluoro_simulator.h"

#include <chrono>
#include <cmath>
#include <string>

#include "render/drr_geometry.h"

namespace af::fluoro {

MovedPatient movePatient(const Volume& volume, const GuidewirePath& path, const Mat4& motion) {
  MovedPatient moved{volume, transformPath(path, motion)};
  moved.volume.setWorldFromVoxel(motion * volume.worldFromVoxel());
  return moved;
}

namespace {

double wrapDeg(double a) {
  a = std::remainder(a, 360.0);  // [-180, 180]
  return a + 0.0;
}

}  // namespace

PoseAtFrame fixedPose(const geometry::CarmPose& pose) {
  return [pose](int) { return pose; };
}

PoseAtFrame primarySweep(const geometry::CarmPose& start, double sweepDeg, int frameCount) {
  const double perFrame = frameCount > 1 ? sweepDeg / double(frameCount - 1) : 0.0;
  return [start, perFrame](int i) {
    geometry::CarmPose p = start;
    p.primaryDeg = wrapDeg(start.primaryDeg + perFrame * double(i));
    return p;
  };
}

Status validateFluoroSimulatorOptions(const FluoroSimulatorOptions& o) {
  AF_TRY(checkRange(o.frameCount, kFluoroFrameCountRange, "frame count"));
  AF_TRY(checkRange(o.framesPerSecond, kFramesPerSecondRange, "frame rate"));
  AF_TRY(checkRange(o.stepMm, kDrrStepMmRange, "DRR step"));
  AF_TRY(validateDose(o.photonsPerPixel));
  AF_TRY(validateGuidewireSpec(o.wire));
  if (!(o.wireStartMm >= 0.0 && std::isfinite(o.wireStartMm)))
    return makeError(ErrorCode::InvalidArgument, "guidewire start length must be finite and >= 0 mm");
  AF_TRY(checkRange(o.wireSpeedMmPerS, kWireSpeedMmPerSRange, "guidewire speed"));
  if (o.wireSamplesPerAxis < 1 || o.wireSamplesPerAxis > 16)
    return makeError(ErrorCode::InvalidArgument, "guidewire samples per pixel axis must be 1..16");
  if (o.display) AF_TRY(validateDisplayWindow(*o.display));
  return {};
}

Result<std::unique_ptr<FluoroSimulator>> FluoroSimulator::create(const vk::Context& ctx, const Volume& volume,
                                                                 GuidewirePath path, PoseAtFrame poses,
                                                                 std::optional<geometry::CalibrationTable> calibration,
                                                                 const FluoroSimulatorOptions& options) {
  AF_TRY(validateFluoroSimulatorOptions(options));
  if (!poses) return makeError(ErrorCode::InvalidArgument, "fluoroscopy simulator needs a pose for every frame");
  if (options.withGuidewire && path.pointsMm.size() < 2)
    return makeError(ErrorCode::InvalidArgument, "fluoroscopy simulator needs a guidewire path of two or more points");
  std::unique_ptr<FluoroSimulator> sim(new FluoroSimulator());
  sim->ctx_ = &ctx;
  sim->path_ = std::move(path);
  sim->poses_ = std::move(poses);
  sim->calibration_ = std::move(calibration);
  sim->options_ = options;
  sim->voxelFromWorld_ = volume.voxelFromWorld();
  AF_ASSIGN(sim->drr_, render::DrrRenderer::create(ctx));
  AF_ASSIGN(sim->texture_, vk::uploadVolume(ctx, volume));
  // The stream keeps one detector size; a pose sequence that changes it is rejected per frame.
  AF_ASSIGN(const geometry::CarmGeometry first, sim->geometryAt(0));
  sim->width_ = first.widthPx;
  sim->height_ = first.heightPx;
  if (options.display) {
    sim->window_ = *options.display;
  } else {
    // One window for the whole stream, from frame 0's noise-free depth (only the display of
    // that first call uses the default window, and it is discarded), so brightness does not
    // pump as the C-arm moves or the wire advances.
    AF_ASSIGN(const SimulatedFrame frame0, sim->simulate(0));
    Image depth = frame0.tissueDepth;
    for (size_t i = 0; i < depth.pixels.size(); ++i) depth.pixels[i] += frame0.wireDepth.pixels[i];
    sim->window_ = displayWindowForDepth(depth);
  }
  return sim;
}

double FluoroSimulator::insertedLengthMm(int frameIndex) const {
  const double t = double(frameIndex) / options_.framesPerSecond;
  return std::min(path_.lengthMm(), options_.wireStartMm + options_.wireSpeedMmPerS * std::max(0.0, t));
}

Result<geometry::CarmGeometry> FluoroSimulator::geometryAt(int frameIndex) const {
  const geometry::CarmPose pose = poses_(frameIndex);
  auto g = geometry::computeCarmGeometry(pose, calibration_ ? &*calibration_ : nullptr);
  if (!g.ok()) return g.error().withContext("C-arm pose of frame " + std::to_string(frameIndex));
  return g;
}

Result<SimulatedFrame> FluoroSimulator::simulate(int frameIndex) const {
  if (frameIndex < 0) return makeError(ErrorCode::InvalidArgument, "frame index must be >= 0");
  const auto t0 = std::chrono::steady_clock::now();
  SimulatedFrame out;
  AF_ASSIGN(out.geometry, geometryAt(frameIndex));
  if (width_ > 0 && (out.geometry.widthPx != width_ || out.geometry.heightPx != height_))
    return makeError(ErrorCode::InvalidArgument, "C-arm pose of frame " + std::to_string(frameIndex) +
                                                     " changes the detector size during the stream");
  const PerspectiveProjection projection = render::perspectiveFromCarm(out.geometry, options_.stepMm);
  render::KernelTiming timing;
  AF_ASSIGN(out.tissueDepth, drr_->lineIntegrals(*texture_, voxelFromWorld_, projection, options_.attenuation, &timing));
  out.drrGpuMs = timing.gpuMs;
  out.drrTotalMs = timing.totalMs;

  out.wireDepth = Image(out.geometry.widthPx, out.geometry.heightPx);
  if (options_.withGuidewire) {
    out.insertedMm = insertedLengthMm(frameIndex);
    out.tipWorldMm = path_.pointAt(out.insertedMm);
    out.tipPx = geometry::project(out.geometry, out.tipWorldMm).pixel;
    AF_TRY(addGuidewireDepth(out.geometry, path_.inserted(out.insertedMm), options_.wire, out.wireDepth,
                             options_.wireSamplesPerAxis));
  }
  Image depth = out.tissueDepth;
  for (size_t i = 0; i < depth.pixels.size(); ++i) depth.pixels[i] += out.wireDepth.pixels[i];
  out.counts = options_.quantumNoise ? sampleCounts(depth, options_.photonsPerPixel, options_.seed, frameIndex)
                                     : expectedCounts(depth, options_.photonsPerPixel);
  out.frame.image = displayFromCounts(out.counts, options_.photonsPerPixel, window_);
  out.frame.index = frameIndex;
  out.frame.timeSeconds = double(frameIndex) / options_.framesPerSecond;
  out.frameMs = millisecondsSince(t0);
  return out;
}

Result<std::optional<FluoroFrame>> FluoroSimulator::next() {
  if (nextIndex_ >= options_.frameCount) return std::optional<FluoroFrame>{};
  AF_ASSIGN(SimulatedFrame f, simulate(nextIndex_));
  ++nextIndex_;
  return std::optional<FluoroFrame>(std::move(f.frame));
}

std::string FluoroSimulator::describe() const {
  return "simulated fluoroscopy, " + std::to_string(options_.frameCount) + " frames of " + std::to_string(width_) + " x " +
         std::to_string(height_) + " at " + std::to_string(options_.framesPerSecond) + " fps, N0 " +
         std::to_string(options_.photonsPerPixel);
}

}  // namespace af::fluoro

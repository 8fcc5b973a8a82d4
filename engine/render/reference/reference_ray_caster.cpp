#include "render/reference/reference_ray_caster.h"

#include <algorithm>
#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "render/reference/reference_march.h"

namespace af::render::reference {

namespace {

double windowGrey(double value, double low, double high) {
  return std::clamp((value - low) / (high - low), 0.0, 1.0);
}

}  // namespace

Result<ReferenceRayCaster> ReferenceRayCaster::create(const Volume& volume, const VolumeRenderSettings& settings,
                                                      const ReferenceOptions& options) {
  AF_TRY(validateRenderSettings(settings));
  if (settings.mode == CompositeMode::Dvr && settings.classification == Classification::Pre &&
      settings.interpolation == Interpolation::Cubic)
    return makeError(ErrorCode::InvalidArgument,
                     "pre-classification interpolates the classified field, which the reference defines for "
                     "nearest and linear only: cubic interpolation needs post-classification or pre-integration");
  if (!(options.preintegrationSubsteps >= 1 && options.preintegrationSubsteps <= 1 << 20))
    return makeError(ErrorCode::InvalidArgument, "pre-integration sub-steps must be in [1, 1048576], not " +
                                                     std::to_string(options.preintegrationSubsteps));
  if (!(options.threads >= 0 && options.threads <= 4096))
    return makeError(ErrorCode::InvalidArgument, "reference threads must be in [0, 4096] (0: one per core)");
  if (volume.voxelCount() <= 0) return makeError(ErrorCode::InvalidArgument, "the volume has no voxels");
  ReferenceRayCaster c;
  c.settings_ = settings;
  c.options_ = options;
  c.grid_ = ScalarGrid::fromVolume(volume);
  if (settings.mode == CompositeMode::Dvr && settings.classification == Classification::Pre)
    c.classified_ = ClassifiedGrid::classify(c.grid_, settings.transferFunction);
  c.voxelFromWorld_ = volume.voxelFromWorld();
  // d value / d world = (d voxel / d world)^T d value / d voxel.
  c.worldGradientFromVoxelGradient_ = glm::transpose(Mat3(volume.voxelFromWorld()));
  return c;
}

std::array<double, 4> ReferenceRayCaster::castRay(const Vec3& originMm, const Vec3& unitDirection, double nearMm,
                                                  ReferenceStats* stats) const {
  const VolumeRenderSettings& s = settings_;
  const RaySpan ray = clipRay(grid_.dims(), voxelFromWorld_, s.clipPlanes, originMm, unitDirection, nearMm, RayLattice(s.stepMm, s.adaptive));
  const MarchContext ctx{grid_, classified_ ? &*classified_ : nullptr, s, options_, worldGradientFromVoxelGradient_};
  int64_t samples = 0;
  std::array<double, 4> out;
  if (s.mode == CompositeMode::Dvr) {
    out = marchDvr(ctx, ray, samples);
  } else if (s.mode == CompositeMode::Iso) {
    out = marchIso(ctx, ray, samples);
  } else if (ray.empty()) {
    out = {0.0, 0.0, 0.0, s.missValue};
  } else {
    const double value = marchScalar(ctx, ray, samples);
    double grey = windowGrey(value, s.windowLow, s.windowHigh);
    // X-ray sum: bright where little is attenuated, as a fluoroscopy monitor shows it.
    if (s.mode == CompositeMode::XraySum) grey = 1.0 - grey;
    out = {grey, grey, grey, value};
  }
  if (stats) {
    stats->samples += samples;
    stats->raysHit += ray.empty() ? 0 : 1;
  }
  return out;
}

double ReferenceRayCaster::valueAt(const Vec3& worldMm) const {
  return grid_.sample(transformPoint(voxelFromWorld_, worldMm), settings_.interpolation);
}

Vec3 ReferenceRayCaster::gradientAt(const Vec3& worldMm) const {
  const MarchContext ctx{grid_, nullptr, settings_, options_, worldGradientFromVoxelGradient_};
  return ctx.gradientWorld(transformPoint(voxelFromWorld_, worldMm));
}

Result<std::array<double, 4>> referenceRay(const Volume& volume, const Vec3& originMm, const Vec3& unitDirection,
                                           double nearMm, const VolumeRenderSettings& settings,
                                           const ReferenceOptions& options) {
  if (!allFinite(originMm) || !allFinite(unitDirection) || !(std::abs(glm::length(unitDirection) - 1.0) < 1e-9))
    return makeError(ErrorCode::InvalidArgument, "a reference ray needs a finite origin and a unit direction");
  if (!std::isfinite(nearMm)) return makeError(ErrorCode::InvalidArgument, "the near distance must be finite");
  auto caster = ReferenceRayCaster::create(volume, settings, options);
  if (!caster.ok()) return caster.error();
  return caster->castRay(originMm, unitDirection, nearMm);
}

Result<Image> referenceVolumeRender(const Volume& volume, const geometry::Camera& camera,
                                    const VolumeRenderSettings& settings, int width, int height,
                                    const ReferenceOptions& options, ReferenceStats* stats) {
  if (width < 1 || height < 1 || width > geometry::kMaxCameraPx || height > geometry::kMaxCameraPx)
    return makeError(ErrorCode::InvalidArgument, "reference image size " + std::to_string(width) + " x " +
                                                     std::to_string(height) + " is outside 1.." +
                                                     std::to_string(geometry::kMaxCameraPx) + " pixels per side");
  auto created = ReferenceRayCaster::create(volume, settings, options);
  if (!created.ok()) return created.error();
  const ReferenceRayCaster& caster = created.value();
  // The un-advanced origins: the lattice is anchored there and nearMm is a clip (raycast.comp
  // starts t0 at the near distance from origin00, not at an origin moved by it).
  const geometry::RayGrid grid = camera.rayGridForTarget(width, height);

  Image image(width, height, 4);
  const int hw = int(std::thread::hardware_concurrency());
  const int threads = std::clamp(options.threads > 0 ? options.threads : std::max(1, hw), 1, height);
  std::vector<ReferenceStats> perThread(static_cast<size_t>(threads));
  std::atomic<int> nextRow{0};
  auto work = [&](int worker) {
    ReferenceStats& local = perThread[size_t(worker)];
    for (int j = nextRow++; j < height; j = nextRow++)
      for (int i = 0; i < width; ++i) {
        const Vec3 dir = glm::normalize(grid.direction(double(i), double(j)));
        const std::array<double, 4> c = caster.castRay(grid.origin(double(i), double(j)), dir, grid.nearMm, &local);
        for (int ch = 0; ch < 4; ++ch) image.at(i, j, ch) = float(c[size_t(ch)]);
      }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& t : pool) t.join();
  if (stats)
    for (const ReferenceStats& s : perThread) {
      stats->samples += s.samples;
      stats->raysHit += s.raysHit;
    }
  return image;
}

}  // namespace af::render::reference

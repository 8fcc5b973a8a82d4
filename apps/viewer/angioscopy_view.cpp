#include "apps/viewer/angioscopy_view.h"

#include <algorithm>
#include <cmath>

#include "analysis/vessel_analysis.h"
#include "angioscopy/angioscopy_preset.h"

namespace af::app {

namespace {
constexpr double kWheelForce = 300.0;     // per wheel step, for one frame: about 10 mm/s more speed
constexpr double kDragTorque = 0.6;       // per pixel dragged
constexpr double kStillSpeedMmPerS = 0.05, kStillTurnRadPerS = 0.005;

// A free point and direction in the widest lumen: the voxel farthest from any wall (city-block
// distance over the voxel grid, two raster passes; beyond the grid counts as wall), looking along
// the axis or diagonal with the longest free run. Free as CameraPhysics::isFree defines it.
Result<angioscopy::CameraState> automaticStart(const Volume& v, const angioscopy::OpacityField& field,
                                               const angioscopy::CameraBody& body) {
  auto isFree = [&](const Vec3& p) { return field.contains(p) && field.cellOpacity(p) < body.opacityLimit; };
  const Dims3 d = v.dims();
  std::vector<uint8_t> dist(size_t(v.voxelCount()));
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i)
        dist[size_t(v.index(i, j, k))] = field.voxelOpacity(i, j, k) < body.opacityLimit ? 255 : 0;
  auto relax = [&](int64_t i, int64_t j, int64_t k, int step) {
    uint8_t& here = dist[size_t(v.index(i, j, k))];
    int best = here;
    for (int axis = 0; axis < 3; ++axis) {
      const int64_t ni = i - step * (axis == 0), nj = j - step * (axis == 1), nk = k - step * (axis == 2);
      const bool inside = ni >= 0 && nj >= 0 && nk >= 0 && ni < d.x && nj < d.y && nk < d.z;
      best = std::min(best, (inside ? int(dist[size_t(v.index(ni, nj, nk))]) : 0) + 1);
    }
    here = uint8_t(std::min(best, 255));
  };
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i)
        if (dist[size_t(v.index(i, j, k))]) relax(i, j, k, 1);
  int maxDist = 0;
  for (int64_t k = d.z - 1; k >= 0; --k)
    for (int64_t j = d.y - 1; j >= 0; --j)
      for (int64_t i = d.x - 1; i >= 0; --i)
        if (dist[size_t(v.index(i, j, k))]) {
          relax(i, j, k, -1);
          maxDist = std::max(maxDist, int(dist[size_t(v.index(i, j, k))]));
        }
  // Candidates: the voxels at least half as deep in a lumen as the deepest (a sphere such as an
  // aneurysm is the deepest, but a camera there sees one wall): the one with the longest free
  // view down a vessel wins, among up to kCandidates spread over the volume.
  constexpr size_t kCandidates = 256;
  std::vector<int64_t> candidates;
  const int deep = std::max(2, maxDist / 2);
  for (int64_t i = 0; i < v.voxelCount(); ++i)
    if (dist[size_t(i)] >= deep) candidates.push_back(i);
  if (candidates.empty()) return makeError(ErrorCode::InvalidArgument, "the volume has no lumen wide enough for the angioscopy camera");
  const double step = 0.25 * std::min({v.spacingMm().x, v.spacingMm().y, v.spacingMm().z});
  Vec3 eye(0.0), bestDir(0.0, 1.0, 0.0);
  double bestRun = -1.0;
  for (size_t c = 0; c < kCandidates && c < candidates.size(); ++c) {
    const int64_t at = candidates[c * candidates.size() / std::min(kCandidates, candidates.size())];
    const Vec3 p = transformPoint(v.worldFromVoxel(), Vec3(double(at % d.x), double((at / d.x) % d.y), double(at / (d.x * d.y))));
    if (!isFree(p)) continue;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Vec3 dir = glm::normalize(Vec3(dx, dy, dz));
          double run = 0.0;
          while (run < 100.0 && isFree(p + (run + step) * dir)) run += step;
          if (run > bestRun) bestRun = run, bestDir = dir, eye = p;
        }
  }
  if (bestRun < 0.0) return makeError(ErrorCode::InvalidArgument, "the volume's lumens are too narrow for the angioscopy camera");
  angioscopy::CameraState s;
  s.positionMm = eye;
  s.forward = bestDir;
  const Vec3 z(0.0, 0.0, 1.0), y(0.0, 1.0, 0.0);
  const Vec3 helper = std::abs(glm::dot(bestDir, z)) < 0.9 ? z : y;
  s.up = glm::normalize(helper - glm::dot(helper, bestDir) * bestDir);
  return s;
}
}  // namespace

Result<std::unique_ptr<AngioscopyView>> AngioscopyView::create(const vk::Context& ctx, const Volume& volume,
                                                               const std::optional<geometry::PinholeParams>& start) {
  std::unique_ptr<AngioscopyView> a(new AngioscopyView());
  a->ctx_ = &ctx;
  a->volume_ = &volume;
  AF_ASSIGN(a->preset_, angioscopy::angioscopyTransferPreset(volume));
  a->settings_ = angioscopy::angioscopySettings(volume, a->preset_);
  a->settings_.depthShading = 0.5;  // as `angiofuse endoscope` renders by default
  AF_ASSIGN(angioscopy::OpacityField field, angioscopy::OpacityField::create(volume, a->preset_.transferFunction));
  a->field_ = std::make_unique<angioscopy::OpacityField>(std::move(field));
  const angioscopy::CameraBody body;
  angioscopy::CameraState s;
  if (start) {
    s.positionMm = start->eyeMm;
    s.forward = glm::normalize(start->direction);
    s.up = glm::normalize(glm::cross(glm::cross(s.forward, start->up), s.forward));
    a->controls_.fovDeg = start->fovDeg;
    a->controls_.nearMm = start->nearMm;
  } else {
    AF_ASSIGN(s, automaticStart(volume, *a->field_, body));
  }
  auto physics = angioscopy::CameraPhysics::create(*a->field_, body, s);
  if (!physics.ok()) return physics.error().withContext("angioscopy start");
  a->physics_.emplace(std::move(physics).value());
  a->start_ = a->physics_->state();
  AF_ASSIGN(a->renderer_, render::VolumeRenderer::create(ctx));
  AF_TRY(a->renderer_->setVolume(volume));
  return a;
}

Status AngioscopyView::applyControls() {
  view_.reset();  // a new zoom policy: a new interactive view at the next frame
  dirty_ = true;
  return angioscopy::validatePickSettings(controls_.pick);
}

Status AngioscopyView::resetPose() {
  AF_TRY(physics_->teleport(start_.positionMm, start_.forward, start_.up));
  dirty_ = true;
  return {};
}

geometry::PinholeParams AngioscopyView::cameraParams() const {
  const int w = view_ ? view_->width() : 256, h = view_ ? view_->height() : 256;
  return physics_->view(controls_.fovDeg, w, h, controls_.nearMm);
}

Result<bool> AngioscopyView::render(const platform::InputEvents& in, double dt, int width, int height, bool& moving) {
  if (!view_) {
    angioscopy::ZoomPolicy policy;
    policy.targetFrameMs = 1000.0 / std::clamp(controls_.targetFps, 1.0, 240.0);
    AF_ASSIGN(view_, angioscopy::InteractiveView::create(*ctx_, *renderer_, width, height, policy));
    dirty_ = true;
  } else if (view_->width() != width || view_->height() != height) {
    AF_TRY(view_->resize(width, height));
    dirty_ = true;
  }
  if (in.resetView) AF_TRY(resetPose());
  angioscopy::CameraInput input;
  input.forceLocal.z = controls_.thrust + kWheelForce * in.scroll;
  input.torqueLocal = {-kDragTorque * in.dragY, -kDragTorque * in.dragX, 0.0};
  const Vec3 before = physics_->state().positionMm;
  if (flying_) {
    const double s0 = fly_->position();
    const angioscopy::CameraPose pose = fly_->advance(controls_.flySpeedMmPerS, std::clamp(dt, 0.0, 0.1));
    // The centreline runs through the lumen; a pose the camera may not take (a narrowing
    // below the camera's probe) or the path's end stops the flight.
    if (!physics_->teleport(pose.positionMm, pose.forward, pose.up).ok() || fly_->position() == s0) flying_ = false;
  } else {
    physics_->step(input, std::clamp(dt, 0.0, 0.1));
  }
  const angioscopy::CameraState& st = physics_->state();
  const bool inMotion = glm::length(st.velocityMmPerS) > kStillSpeedMmPerS ||
                        glm::length(st.angularVelocityLocal) > kStillTurnRadPerS || st.positionMm != before ||
                        in.dragX != 0.0 || in.dragY != 0.0;
  moving = inMotion && controls_.zoomRendering;
  // Render while moving, once when the motion stops (the full-resolution frame), on changes.
  if (!inMotion && !wasMoving_ && !dirty_) return false;
  AF_ASSIGN(const geometry::PinholeCamera camera, geometry::PinholeCamera::create(cameraParams()));
  AF_ASSIGN(angioscopy::ViewFrame f, view_->renderFrame(camera, settings_, moving, false));
  lastScale_ = f.scale;
  wasMoving_ = inMotion;
  dirty_ = false;
  return true;
}

Status AngioscopyView::startFlyThrough() {
  if (!centrelines_) {
    AF_ASSIGN(analysis::VesselAnalysis a, analysis::analyzeVessels(*volume_));
    centrelines_ = std::move(a.graph);
  }
  const Vec3 eye = physics_->state().positionMm;
  const analysis::CentrelineSegment* nearest = nullptr;
  double best = 1e300, arcAtBest = 0.0;
  for (const analysis::CentrelineSegment& seg : centrelines_->segments) {
    double arc = 0.0;
    for (size_t i = 0; i < seg.pointsMm.size(); ++i) {
      if (i > 0) arc += glm::length(seg.pointsMm[i] - seg.pointsMm[i - 1]);
      if (const double d = glm::length(seg.pointsMm[i] - eye); d < best) best = d, nearest = &seg, arcAtBest = arc;
    }
  }
  if (!nearest) return makeError(ErrorCode::InvalidArgument, "the vessel analysis found no centreline to fly along");
  AF_ASSIGN(angioscopy::FlyThrough fly, angioscopy::FlyThrough::create(nearest->pointsMm, physics_->state().up));
  fly_.emplace(std::move(fly));
  fly_->seek(arcAtBest);
  flyStartMm_ = fly_->position();
  flying_ = true;
  dirty_ = true;
  return {};
}

Status AngioscopyView::addRulerPoint(const Vec2& pixel) {
  if (!pending_) {
    pending_ = pixel;
    return {};
  }
  const Vec2 first = *pending_;
  pending_.reset();
  AF_ASSIGN(const geometry::PinholeCamera camera, geometry::PinholeCamera::create(cameraParams()));
  AF_ASSIGN(angioscopy::Ruler ruler, angioscopy::Ruler::fromPixels(*field_, controls_.pick, camera, first, pixel));
  rulers_.push_back(std::move(ruler));
  return {};
}

std::optional<std::pair<size_t, int>> AngioscopyView::rulerEndAt(const Vec2& pixel, double radiusPx) const {
  for (size_t r = 0; r < rulers_.size(); ++r)
    for (int end = 0; end < 2; ++end)
      if (const auto p = project(rulers_[r].end(end).pick.pointMm); p && glm::length(*p - pixel) <= radiusPx)
        return std::make_pair(r, end);
  return std::nullopt;
}

Status AngioscopyView::dragRulerEnd(size_t ruler, int end, const Vec2& pixel) {
  if (ruler >= rulers_.size()) return makeError(ErrorCode::InvalidArgument, "no ruler " + std::to_string(ruler + 1));
  AF_ASSIGN(const geometry::PinholeCamera camera, geometry::PinholeCamera::create(cameraParams()));
  return rulers_[ruler].dragToPixel(*field_, end, camera, pixel);
}

std::optional<Vec2> AngioscopyView::project(const Vec3& p) const {
  auto camera = geometry::PinholeCamera::create(cameraParams());
  if (!camera.ok()) return std::nullopt;
  const glm::dvec4 clip = camera->clipFromWorld(controls_.nearMm > 0.0 ? controls_.nearMm : 0.1, 1e4) * glm::dvec4(p, 1.0);
  if (!(clip.w > 0.0)) return std::nullopt;
  // Vulkan clip space of the target grid: x, y in [-1, 1] across the pixel edges, y down.
  return Vec2((clip.x / clip.w + 1.0) * 0.5 * camera->width() - 0.5, (clip.y / clip.w + 1.0) * 0.5 * camera->height() - 0.5);
}

}  // namespace af::app

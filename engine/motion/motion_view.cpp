#include "motion/motion_view.h"

#include <cmath>
#include <numeric>
#include <string>

#include "render/drr_geometry.h"

namespace af::motion {

namespace {

// Pixels this close to 0 or 1 are taken as clamped by the frame's display window.
constexpr float kClampMargin = 1.0f / 4096.0f;
constexpr double kRotationStepDeg = 0.5;
constexpr double kTranslationStepMm = 0.5;

int blockFactor(int width, int height, int maxSizePx) {
  const int common = std::gcd(width, height);
  for (int f = 1; f <= common; ++f)
    if (common % f == 0 && std::max(width, height) / f <= maxSizePx) return f;
  return 1;
}

geometry::CarmPose reducedPose(geometry::CarmPose pose, int factor) {
  pose.detectorWidthPx /= factor;
  pose.detectorHeightPx /= factor;
  pose.pixelPitchMm *= double(factor);
  return pose;
}

Image imageFrom(const Gradients& shape, const std::vector<double>& values) {
  Image out(shape.width, shape.height);
  for (size_t i = 0; i < values.size(); ++i) out.pixels[i] = float(values[i]);
  return out;
}

}  // namespace

Result<AnalysedView> analyseView(const MotionView& view, int maxSizePx, double smoothingPx) {
  AF_TRY(geometry::validateCarmPose(view.pose));
  if (view.frame.channels != 1)
    return makeError(ErrorCode::InvalidArgument, "the frame must be a grey image, it has " + std::to_string(view.frame.channels) +
                                  " channels");
  if (view.frame.width != view.pose.detectorWidthPx || view.frame.height != view.pose.detectorHeightPx)
    return makeError(ErrorCode::InvalidArgument, "the frame is " + std::to_string(view.frame.width) + " x " +
                                  std::to_string(view.frame.height) + " pixels but its pose's detector is " +
                                  std::to_string(view.pose.detectorWidthPx) + " x " +
                                  std::to_string(view.pose.detectorHeightPx));
  AnalysedView out;
  out.factor = blockFactor(view.frame.width, view.frame.height, maxSizePx);
  const geometry::CalibrationTable* calibration = view.calibration ? &*view.calibration : nullptr;
  AF_ASSIGN(out.geometry, geometry::computeCarmGeometry(reducedPose(view.pose, out.factor), calibration));
  out.axes = viewFrame(out.geometry);
  std::vector<uint8_t> unclamped(view.frame.pixels.size());
  for (size_t i = 0; i < unclamped.size(); ++i) {
    const float v = view.frame.pixels[i];
    unclamped[i] = std::isfinite(v) && v > kClampMargin && v < 1.0f - kClampMargin;
  }
  out.mask = blockAll(unclamped, view.frame.width, view.frame.height, out.factor);
  Image reduced = blockAverage(view.frame, out.factor);
  for (float& v : reduced.pixels)
    if (!std::isfinite(v)) v = 0.0f;
  out.frame = centralGradients(gaussianSmooth(reduced, smoothingPx));
  return out;
}

Result<DrrModel> DrrModel::create(const vk::Context& ctx, const Volume& volume, double stepMm,
                                  const AttenuationMap& attenuation) {
  if (!(stepMm > 0.0 && stepMm <= 10.0))
    return makeError(ErrorCode::InvalidArgument, "the DRR step must be in (0, 10] mm, got " + std::to_string(stepMm));
  DrrModel m;
  m.ctx_ = &ctx;
  AF_ASSIGN(m.drr_, render::DrrRenderer::create(ctx));
  AF_ASSIGN(m.texture_, vk::uploadVolume(ctx, volume));
  m.voxelFromWorld_ = volume.voxelFromWorld();
  m.stepMm_ = stepMm;
  m.attenuation_ = attenuation;
  return m;
}

Result<Image> DrrModel::modelImage(const AnalysedView& view, const Mat4& patientMotion, double smoothingPx) const {
  const PerspectiveProjection projection = render::perspectiveFromCarm(view.geometry, stepMm_);
  ++drrCount_;
  AF_ASSIGN(Image depth, drr_->lineIntegrals(*texture_, voxelFromWorld_ * glm::inverse(patientMotion), projection,
                                             attenuation_));
  for (float& v : depth.pixels) v = -v;
  return gaussianSmooth(depth, smoothingPx);
}

Result<Gradients> DrrModel::modelAt(const AnalysedView& view, const Mat4& patientMotion, double smoothingPx) const {
  AF_ASSIGN(Image model, modelImage(view, patientMotion, smoothingPx));
  return centralGradients(model);
}

std::vector<Mat4> DrrModel::linearizationMotions(const AnalysedView& view, const Mat4& patientMotion,
                                                bool analyticInPlane) {
  std::vector<Mat4> motions{patientMotion};
  for (int k = 0; k < 6; ++k) {
    if (analyticInPlane && k >= 2) continue;
    MotionParameters p{};
    p[size_t(k)] = k < 3 ? kRotationStepDeg : kTranslationStepMm;
    motions.push_back(motionFromParameters(p, view.axes) * patientMotion);
  }
  return motions;
}

LinearizedView DrrModel::assemble(const AnalysedView& view, const std::vector<Image>& images, bool analyticInPlane) {
  LinearizedView out;
  out.view = &view;
  const Image& base = images.front();
  out.model = centralGradients(base);
  const size_t n = base.pixels.size();
  size_t next = 1;
  for (int k = 0; k < 6; ++k) {
    std::vector<double> column(n, 0.0);
    if (!(analyticInPlane && k >= 2)) {
      const Image& moved = images[next++];
      const double step = k < 3 ? kRotationStepDeg : kTranslationStepMm;
      for (size_t i = 0; i < n; ++i) column[i] = (double(moved.pixels[i]) - base.pixels[i]) / step;
    } else {
      // Image-plane motion of the point on each pixel's ray at the isocentre's depth, by a
      // central difference of project() (calibration included), applied to the model's gradient.
      const geometry::CarmGeometry& g = view.geometry;
      const double isoDistance = glm::dot(g.isocenterWorld - g.sourceWorld, -g.detectorNormalWorld);
      const Vec3 axis = view.axes.axes[k % 3];
      for (int y = 1; y + 1 < base.height; ++y)
        for (int x = 1; x + 1 < base.width; ++x) {
          const geometry::Ray ray = geometry::pixelRay(g, Vec2(x, y));
          const double t = isoDistance / glm::dot(ray.direction, -g.detectorNormalWorld);
          const Vec3 point = ray.at(t);
          const Vec3 velocity = k < 3 ? glm::cross(axis, point - g.isocenterWorld) * degToRad(1.0) : axis;
          const double h = 0.5;
          const Vec2 flow = (geometry::project(g, point + h * velocity).pixel -
                             geometry::project(g, point - h * velocity).pixel) / (2.0 * h);
          const size_t i = size_t(y) * base.width + x;
          column[i] = -(out.model.dx[i] * flow.x + out.model.dy[i] * flow.y);
        }
    }
    out.columns[size_t(k)] = centralGradients(imageFrom(out.model, column));
  }
  return out;
}

Result<LinearizedView> DrrModel::linearize(const AnalysedView& view, const Mat4& patientMotion, double smoothingPx,
                                           bool analyticInPlane, const Image* model) const {
  const std::vector<Mat4> motions = linearizationMotions(view, patientMotion, analyticInPlane);
  std::vector<Image> images;
  for (size_t i = 0; i < motions.size(); ++i) {
    if (i == 0 && model) {
      images.push_back(*model);
      continue;
    }
    AF_ASSIGN(Image image, modelImage(view, motions[i], smoothingPx));
    images.push_back(std::move(image));
  }
  return assemble(view, images, analyticInPlane);
}

}  // namespace af::motion

// The views the motion check compares: a fluoroscopy frame with its C-arm pose, reduced to the
// analysed resolution, and the model of it: the GPU DRR (render/drr_renderer.h) of the
// registered volume moved by a rigid motion, negated (bright = less attenuation, as the frame)
// and smoothed as the frame is, with the derivatives of its gradients with respect to the six
// motion parameters of the view (rigid_motion.h).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "core/perspective_projection.h"
#include "geometry/calibration.h"
#include "geometry/carm_geometry.h"
#include "geometry/carm_pose.h"
#include "motion/image_gradients.h"
#include "motion/rigid_motion.h"
#include "render/drr_renderer.h"
#include "vk/volume_texture.h"

namespace af::motion {

// A fluoroscopy frame as the engine reads it (values in [0, 1], bright = less attenuation, the
// size of the pose's detector) and the pose it was taken at.
struct MotionView {
  geometry::CarmPose pose;
  std::optional<geometry::CalibrationTable> calibration;
  Image frame;
};

// A frame at the analysed resolution.
struct AnalysedView {
  int factor = 1;                   // detector pixels per analysed pixel along each axis
  geometry::CarmGeometry geometry;  // of the analysed grid (same field of view as the frame)
  MotionFrame axes;                 // u, v, w about the isocentre
  Gradients frame;                  // of the smoothed, block-averaged frame
  std::vector<uint8_t> mask;        // 1 where no frame pixel of the block sits at the window's clamp
};

// The smallest block size that brings the longer side to at most maxSizePx and divides both
// sides (1 when none does). Fails when the frame is not the size of the pose's detector.
Result<AnalysedView> analyseView(const MotionView& view, int maxSizePx, double smoothingPx);

// The model image and its derivatives at one motion.
struct LinearizedView {
  const AnalysedView* view = nullptr;
  Gradients model;
  std::array<Gradients, 6> columns;  // d model gradients / d view parameter (deg or mm)
};

class DrrModel {
 public:
  // Uploads the volume; the context must outlive the model.
  static Result<DrrModel> create(const vk::Context& ctx, const Volume& volume, double stepMm,
                                 const AttenuationMap& attenuation);

  // The smoothed negated DRR of the volume moved by patientMotion, and its gradients.
  Result<Image> modelImage(const AnalysedView& view, const Mat4& patientMotion, double smoothingPx) const;
  Result<Gradients> modelAt(const AnalysedView& view, const Mat4& patientMotion, double smoothingPx) const;

  // The model at patientMotion and its six view-parameter derivatives. Rotations about the
  // detector axes u and v are always finite differences of DRRs (they change what overlaps
  // along each ray). With analyticInPlane the other four (rotation about the central ray, the
  // translations) are the image-plane motion field of points at the isocentre's depth applied
  // to the model's gradient: exact for the rotation about the central ray, first order in the
  // depth spread (about 10 % for a head at SOD 800) for the translations: 3 DRRs instead of 7.
  // `model`, when given, is modelImage() at the same motion (it saves a DRR).
  Result<LinearizedView> linearize(const AnalysedView& view, const Mat4& patientMotion, double smoothingPx,
                                   bool analyticInPlane, const Image* model = nullptr) const;

  // linearize() in two parts, so that its DRRs can be spread over several calls (a check run
  // between live frames): the motions whose model images it needs (the base first), and the
  // linearisation assembled from modelImage() at each of them, in that order.
  static std::vector<Mat4> linearizationMotions(const AnalysedView& view, const Mat4& patientMotion,
                                                bool analyticInPlane);
  static LinearizedView assemble(const AnalysedView& view, const std::vector<Image>& images, bool analyticInPlane);

  int drrCount() const { return drrCount_; }

 private:
  const vk::Context* ctx_ = nullptr;
  std::optional<render::DrrRenderer> drr_;
  std::optional<vk::VolumeTexture> texture_;
  Mat4 voxelFromWorld_{1.0};
  double stepMm_ = 2.0;
  AttenuationMap attenuation_;
  mutable int drrCount_ = 0;
};

}  // namespace af::motion

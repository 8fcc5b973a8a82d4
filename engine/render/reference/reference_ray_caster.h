// The CPU reference volume renderer in double: the ground truth every GPU volume image is scored
// against. It implements the contract at the top of render/volume/render_settings.h sample for
// sample, and follows shaders/volume/raycast.comp where the contract leaves a choice open (the
// pending CVP candidate at the ray's end, the secant after the iso bisection, which sample a
// pre-integrated segment is shaded at). It differs from the GPU on purpose only where the GPU
// approximates: the transfer function is evaluated exactly (not through its table),
// pre-integrated segments are integrated exactly (not looked up and length-corrected), and the
// iso crossing can be refined to convergence.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "core/image.h"
#include "core/math.h"
#include "core/result.h"
#include "core/volume.h"
#include "geometry/camera.h"
#include "render/reference/reference_sampling.h"
#include "render/volume/render_settings.h"

namespace af::render::reference {

// Bisection steps of the "converged" iso refinement: the bracket shrinks to h / 2^50, below the
// rounding of t itself for any step the settings accept.
inline constexpr int kConvergedBisectionSteps = 50;

struct ReferenceOptions {
  // Iso: refine the crossing to convergence (the ground truth) instead of the settings'
  // bisectionSteps (the GPU's algorithm, to score the GPU against its own method).
  bool convergedIso = true;
  int preintegrationSubsteps = 256;  // midpoint-rule sub-steps per pre-integrated segment
  int threads = 0;                   // rows in parallel; 0: hardware_concurrency (at least 1)
};

struct ReferenceStats {
  int64_t samples = 0;  // lattice samples taken (iso refinement and gradient taps not counted)
  int64_t raysHit = 0;  // rays whose clipped interval holds at least one lattice sample
};

// Prepared once per volume and settings (the physical values, and for pre-classification the
// classified field), then any number of rays; castRay is const and thread-safe.
class ReferenceRayCaster {
 public:
  // Validates the settings (validateRenderSettings) and refuses what the reference cannot
  // define: cubic interpolation with pre-classification, non-positive pre-integration sub-steps.
  static Result<ReferenceRayCaster> create(const Volume& volume, const VolumeRenderSettings& settings,
                                           const ReferenceOptions& options = {});

  // rgba of the ray originMm + t unitDirection (world mm) with the lattice t_k = k h anchored at
  // originMm and t >= nearMm a clip, as the GPU writes it: Dvr (C + T background, 1 - T); Iso
  // (shaded surface, 1) or (background, 0); scalar modes (grey, grey, grey, value) or
  // (0, 0, 0, missValue) for a ray without samples.
  std::array<double, 4> castRay(const Vec3& originMm, const Vec3& unitDirection, double nearMm,
                                ReferenceStats* stats = nullptr) const;

  // The interpolated field and its gradient (world units) at a world point, as every mode reads
  // them: probes for tests and for scoring GPU gradients.
  double valueAt(const Vec3& worldMm) const;
  Vec3 gradientAt(const Vec3& worldMm) const;

  const VolumeRenderSettings& settings() const { return settings_; }

 private:
  ReferenceRayCaster() = default;

  VolumeRenderSettings settings_;
  ReferenceOptions options_;
  ScalarGrid grid_;
  std::optional<ClassifiedGrid> classified_;
  Mat4 voxelFromWorld_{1.0};
  Mat3 worldGradientFromVoxelGradient_{1.0};  // transpose of voxelFromWorld's 3x3
};

// One ray, for tests: create() then castRay().
Result<std::array<double, 4>> referenceRay(const Volume& volume, const Vec3& originMm, const Vec3& unitDirection,
                                           double nearMm, const VolumeRenderSettings& settings,
                                           const ReferenceOptions& options = {});

// 4-channel image (rgba as the GPU writes it) of the camera's ray grid resampled to
// width x height (Camera::rayGridForTarget). Rows run on options.threads threads; every pixel
// is computed alone, so the image does not depend on the thread count.
Result<Image> referenceVolumeRender(const Volume& volume, const geometry::Camera& camera,
                                    const VolumeRenderSettings& settings, int width, int height,
                                    const ReferenceOptions& options = {}, ReferenceStats* stats = nullptr);

}  // namespace af::render::reference

// Where a ray takes its samples (render/volume/render_settings.h, "Rays"): the uniform lattice
// t_k = k h, or the adaptive lattice of virtual angioscopy (seed 002, "adaptive sampling"),
// whose spacing grows in proportion to the distance from the eye so that resolution is fine
// close to the viewer and coarse in the background:
//   h(t) = h                 for t <= a            (a = fullResolutionMm)
//        = h t / a           for a < t <= b        (b = a hMax / h)
//        = hMax              beyond.
// Samples sit where the sample count u(t) = integral of dt / h(t) is an integer:
//   u(t) = t / h                              t <= a
//        = a/h + (a/h) ln(t / a)              a < t <= b
//        = u(b) + (t - b) / hMax              t > b
// and t_k = u^-1(k). The lattice is anchored at the ray's origin (the eye), so skipping and clip
// planes never move a sample. Each sample stands for the segment to the next one: its
// thickness is t_k+1 - t_k (the extinction is integrated over it, so brightness does not change
// with the spacing), or h when opacity correction is off (only to show what the correction does).
// The GPU evaluates the same formulas in float (shaders/volume/ray.glsl).
#pragma once

#include <cmath>
#include <cstdint>

#include "core/input_range.h"
#include "core/result.h"

namespace af::render {

// The full-resolution distance a user gives (docs/INPUT_RANGES.md; `endoscope --adaptive-near-mm`,
// a scene's volume_view.render.adaptive.full_resolution_mm), checked by validateAdaptiveSampling.
inline constexpr InputRange kAdaptiveFullResolutionMmRange{0.01, 1e5, "mm",
                                                           "the spacing stays the ray step this far from the eye; "
                                                           "100 m is beyond any volume"};

struct AdaptiveSampling {
  bool enabled = false;
  double fullResolutionMm = 10.0;  // a: the spacing stays stepMm up to this distance from the eye
  double maxStepMm = 2.0;          // hMax: the spacing never grows beyond this
  bool opacityCorrection = true;   // off: every sample integrated over stepMm (wrong; for tests)
};

class RayLattice {
 public:
  RayLattice() = default;
  explicit RayLattice(double stepMm) : h_(stepMm) {}
  RayLattice(double stepMm, const AdaptiveSampling& adaptive);

  bool adaptive() const { return adaptive_; }
  double stepMm() const { return h_; }
  // u(t): the continuous sample index at distance t (mm).
  double index(double tMm) const;
  // t_k = u^-1(k).
  double position(int64_t k) const;
  // The length over which sample k's extinction is integrated.
  double thickness(int64_t k) const;
  // The local spacing h(t).
  double spacingAt(double tMm) const;
  // The samples in [t0, t1]: kFirst = ceil(u(t0)), kLast = floor(u(t1)).
  void range(double t0, double t1, int64_t& kFirst, int64_t& kLast) const;

  double fullResolutionMm() const { return a_; }
  double maxStepMm() const { return hMax_; }
  bool opacityCorrection() const { return correction_; }

 private:
  double h_ = 1.0, a_ = 0.0, hMax_ = 1.0, b_ = 0.0, ua_ = 0.0, ub_ = 0.0;
  bool adaptive_ = false, correction_ = true;
};

// Ranges: fullResolutionMm in [1e-2, 1e5] mm, maxStepMm in [stepMm, 100] mm.
Status validateAdaptiveSampling(const AdaptiveSampling& adaptive, double stepMm);

}  // namespace af::render

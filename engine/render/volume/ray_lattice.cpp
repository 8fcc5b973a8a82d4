#include "render/volume/ray_lattice.h"

#include <string>

namespace af::render {

RayLattice::RayLattice(double stepMm, const AdaptiveSampling& s) : h_(stepMm) {
  if (!s.enabled) return;
  adaptive_ = true;
  correction_ = s.opacityCorrection;
  a_ = s.fullResolutionMm;
  hMax_ = s.maxStepMm;
  b_ = a_ * hMax_ / h_;
  ua_ = a_ / h_;
  ub_ = ua_ + ua_ * std::log(b_ / a_);
}

double RayLattice::index(double t) const {
  if (!adaptive_ || t <= a_) return t / h_;
  if (t <= b_) return ua_ + ua_ * std::log(t / a_);
  return ub_ + (t - b_) / hMax_;
}

double RayLattice::position(int64_t k) const {
  const double u = double(k);
  if (!adaptive_ || u <= ua_) return u * h_;
  if (u <= ub_) return a_ * std::exp((u - ua_) / ua_);
  return b_ + (u - ub_) * hMax_;
}

double RayLattice::thickness(int64_t k) const {
  if (!adaptive_ || !correction_) return h_;
  return position(k + 1) - position(k);
}

double RayLattice::spacingAt(double t) const {
  if (!adaptive_ || t <= a_) return h_;
  if (t <= b_) return h_ * t / a_;
  return hMax_;
}

void RayLattice::range(double t0, double t1, int64_t& kFirst, int64_t& kLast) const {
  kFirst = int64_t(std::ceil(index(t0)));
  kLast = int64_t(std::floor(index(t1)));
}

Status validateAdaptiveSampling(const AdaptiveSampling& s, double stepMm) {
  if (!s.enabled) return {};
  auto bad = [](const std::string& m) { return makeError(ErrorCode::InvalidArgument, m); };
  AF_TRY(checkRange(s.fullResolutionMm, kAdaptiveFullResolutionMmRange, "adaptive sampling: full-resolution distance"));
  if (!(s.maxStepMm >= stepMm && s.maxStepMm <= 100.0))
    return bad("adaptive sampling: largest step " + std::to_string(s.maxStepMm) + " mm is outside [step " +
               std::to_string(stepMm) + ", 100] mm");
  return {};
}

}  // namespace af::render

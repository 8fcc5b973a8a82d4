#include "render/volume/render_settings.h"

#include <cmath>

namespace af::render {

namespace {

template <typename Enum, size_t N>
Result<Enum> fromName(const std::string& name, const std::array<std::pair<const char*, Enum>, N>& table,
                      const char* what) {
  std::string known;
  for (const auto& [n, e] : table) {
    if (name == n) return e;
    known += (known.empty() ? "" : ", ") + std::string(n);
  }
  return makeError(ErrorCode::InvalidArgument, std::string("unknown ") + what + " '" + name + "' (one of " + known + ")");
}

template <typename Enum, size_t N>
const char* toName(Enum e, const std::array<std::pair<const char*, Enum>, N>& table) {
  for (const auto& [n, v] : table)
    if (v == e) return n;
  return "?";
}

constexpr std::array<std::pair<const char*, CompositeMode>, 7> kModes{{{"dvr", CompositeMode::Dvr},
                                                                      {"mip", CompositeMode::Mip},
                                                                      {"minip", CompositeMode::MinIp},
                                                                      {"xray", CompositeMode::XrayAverage},
                                                                      {"xraysum", CompositeMode::XraySum},
                                                                      {"cvp", CompositeMode::Cvp},
                                                                      {"iso", CompositeMode::Iso}}};
constexpr std::array<std::pair<const char*, Classification>, 3> kClassifications{
    {{"pre", Classification::Pre}, {"post", Classification::Post}, {"preintegrated", Classification::Preintegrated}}};
constexpr std::array<std::pair<const char*, Interpolation>, 3> kInterpolations{
    {{"nearest", Interpolation::Nearest}, {"linear", Interpolation::Linear}, {"cubic", Interpolation::Cubic}}};

bool finite(double v) { return std::isfinite(v); }

}  // namespace

const char* compositeModeName(CompositeMode m) { return toName(m, kModes); }
Result<CompositeMode> compositeModeFromName(const std::string& n) { return fromName(n, kModes, "mode"); }
const char* classificationName(Classification c) { return toName(c, kClassifications); }
Result<Classification> classificationFromName(const std::string& n) {
  return fromName(n, kClassifications, "classification");
}
const char* interpolationName(Interpolation i) { return toName(i, kInterpolations); }
Result<Interpolation> interpolationFromName(const std::string& n) {
  return fromName(n, kInterpolations, "interpolation");
}

double gradientOpacityFactor(const std::vector<GradientOpacityPoint>& pts, double g) {
  if (pts.empty()) return 1.0;
  if (g <= pts.front().gradientPerMm) return pts.front().factor;
  for (size_t i = 1; i < pts.size(); ++i)
    if (g <= pts[i].gradientPerMm) {
      const double w = (g - pts[i - 1].gradientPerMm) / (pts[i].gradientPerMm - pts[i - 1].gradientPerMm);
      return pts[i - 1].factor + w * (pts[i].factor - pts[i - 1].factor);
    }
  return pts.back().factor;
}

Status validateRenderSettings(const VolumeRenderSettings& s) {
  auto bad = [](const std::string& m) { return makeError(ErrorCode::InvalidArgument, m); };
  AF_TRY(checkRange(s.stepMm, kRayStepMmRange, "step_mm"));
  if (!finite(s.windowLow) || !finite(s.windowHigh) || !(s.windowLow < s.windowHigh))
    return bad("display window needs finite low < high");
  AF_TRY(checkRange(s.earlyTerminationTransmittance, kEarlyTerminationRange, "early_termination"));
  if (!(s.bisectionSteps >= 0 && s.bisectionSteps <= 40)) return bad("bisection steps must be in [0, 40]");
  AF_TRY(checkRange(s.depthShading, kDepthShadingRange, "depth_shading"));
  AF_TRY(checkRange(s.isoRefineStepMm, kIsoRefineStepMmRange, "iso_refine_mm"));
  if (!finite(s.depthNearMm) || !finite(s.depthFarMm) || !(s.depthNearMm < s.depthFarMm))
    return bad("depth shading needs finite near < far");
  if (!finite(s.missValue) || !finite(s.cvpThreshold) || !finite(s.isoValue)) return bad("thresholds must be finite");
  if (!finite(s.attenuation.muPerValue) || !finite(s.attenuation.muOffset)) return bad("attenuation map must be finite");
  for (double c : s.surfaceRgb)
    if (!(c >= 0.0 && c <= 1.0)) return bad("surface colour must be in [0, 1]");
  for (double c : s.background)
    if (!(c >= 0.0 && c <= 1.0)) return bad("background colour must be in [0, 1]");
  const ShadingParams& sh = s.shade;
  if (!(sh.ambient >= 0 && sh.ambient <= 10 && sh.diffuse >= 0 && sh.diffuse <= 10 && sh.specular >= 0 &&
        sh.specular <= 10 && sh.shininess >= 1 && sh.shininess <= 1024 && sh.minGradientPerMm >= 0 &&
        finite(sh.minGradientPerMm)))
    return bad("shading coefficients out of range (ambient, diffuse, specular in [0, 10], shininess in [1, 1024])");
  for (size_t i = 0; i < s.gradientOpacity.size(); ++i) {
    const auto& p = s.gradientOpacity[i];
    if (!finite(p.gradientPerMm) || !(p.factor >= 0.0 && p.factor <= 1e3))
      return bad("gradient opacity point " + std::to_string(i) + ": needs a finite gradient and a factor in [0, 1000]");
    if (i > 0 && !(p.gradientPerMm > s.gradientOpacity[i - 1].gradientPerMm))
      return bad("gradient opacity points must increase strictly in gradient");
  }
  if (s.method == RenderMethod::Slicing) {
    if (s.mode != CompositeMode::Dvr) return bad("texture slicing renders dvr only (ray casting does every mode)");
    if (s.classification == Classification::Pre) return bad("texture slicing classifies post or preintegrated, not pre");
    if (!s.gradientOpacity.empty() || !s.widgets.empty())
      return bad("texture slicing has no gradient (2-D) transfer function");
  }
  if ((!s.gradientOpacity.empty() || !s.widgets.empty()) && s.classification != Classification::Post)
    return bad("a gradient (2-D) transfer function needs post-classification");
  if (s.adaptive.enabled) {
    if (auto st = validateAdaptiveSampling(s.adaptive, s.stepMm); !st.ok()) return st;
    const bool lattice = s.mode == CompositeMode::Dvr || s.mode == CompositeMode::Iso || s.mode == CompositeMode::Mip ||
                         s.mode == CompositeMode::MinIp || s.mode == CompositeMode::Cvp;
    if (!lattice) return bad("adaptive sampling goes with dvr, iso, mip, minip and cvp (the x-ray modes sum equal steps)");
    if (s.classification == Classification::Preintegrated)
      return bad("adaptive sampling needs pre- or post-classification (the pre-integration table is for one step)");
  }
  for (const HalfSpace& h : s.clipPlanes)
    if (!allFinite(h.normal) || !finite(h.offset) || !(glm::length(h.normal) > 1e-12))
      return bad("clip planes need a finite, non-zero normal and a finite offset");
  return {};
}

}  // namespace af::render

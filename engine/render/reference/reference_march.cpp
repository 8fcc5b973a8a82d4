#include "render/reference/reference_march.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "render/reference/reference_classify.h"
#include "render/volume/transfer_tables.h"
#include "shared/volume_render.h"

namespace af::render::reference {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// As shaders/volume/ray.glsl clipToBox: a ray parallel to a face pair outside it is empty.
void clipToBox(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double& t0, double& t1) {
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) t1 = -kInf;
    } else {
      const double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
  }
}

void clipToHalfSpace(const Vec3& o, const Vec3& d, const HalfSpace& h, double& t0, double& t1) {
  const double nd = glm::dot(h.normal, d), excess = glm::dot(h.normal, o) - h.offset;
  if (nd == 0.0) {
    if (excess > 0.0) t1 = -kInf;
  } else if (nd > 0.0) {
    t1 = std::min(t1, -excess / nd);
  } else {
    t0 = std::max(t0, -excess / nd);
  }
}

}  // namespace

RaySpan clipRay(const Dims3& dims, const Mat4& voxelFromWorld, const std::vector<HalfSpace>& clipPlanes,
                const Vec3& originMm, const Vec3& unitDirection, double nearMm, const RayLattice& lattice) {
  RaySpan r;
  r.originMm = originMm;
  r.direction = unitDirection;
  r.voxelOrigin = transformPoint(voxelFromWorld, originMm);
  r.voxelDirection = Mat3(voxelFromWorld) * unitDirection;
  r.lattice = lattice;
  double t0 = nearMm, t1 = kInf;
  clipToBox(r.voxelOrigin, r.voxelDirection, Vec3(-0.5), Vec3(double(dims.x), double(dims.y), double(dims.z)) - 0.5,
            t0, t1);
  for (const HalfSpace& h : clipPlanes) clipToHalfSpace(originMm, unitDirection, h, t0, t1);
  if (!(t0 <= t1)) return r;
  r.tEnter = t0;
  r.tExit = t1;
  lattice.range(t0, t1, r.kFirst, r.kLast);
  return r;
}

std::array<double, 3> MarchContext::shadeSample(const std::array<double, 3>& rgb, const Vec3& voxel,
                                                const Vec3& viewDir, double tMm, bool lit) const {
  std::array<double, 3> out = rgb;
  if (lit) out = blinnPhong(out, gradientWorld(voxel), viewDir, settings.shade);
  if (settings.depthShading > 0.0)
    out = depthShade(out, tMm, settings.depthShading, settings.depthNearMm, settings.depthFarMm);
  return out;
}

std::array<double, 4> marchDvr(const MarchContext& ctx, const RaySpan& ray, int64_t& samples) {
  const VolumeRenderSettings& s = ctx.settings;
  // The optical depth so far gives the output alpha = 1 - exp(-depth) without cancellation;
  // T = prod (1 - alpha_k) weighs the samples (1 - alpha_k is exp(-tau_k h) to an ulp).
  double depth = 0.0, transmittance = 1.0;
  std::array<double, 3> color{0.0, 0.0, 0.0};
  auto add = [&](const std::array<double, 3>& rgb, double sampleDepth) {
    const double alpha = opacityOf(sampleDepth);
    for (size_t c = 0; c < 3; ++c) color[c] += transmittance * alpha * rgb[c];
    depth += sampleDepth;
    transmittance *= 1.0 - alpha;
  };
  double front = 0.0;
  bool haveFront = false;
  for (int64_t k = ray.kFirst; k <= ray.kLast; ++k) {
    const double t = ray.lattice.position(k), h = ray.lattice.thickness(k);
    const Vec3 p = ray.voxelAt(t);
    ++samples;
    if (s.classification == Classification::Pre) {
      const std::array<double, 4> c = ctx.classified->sample(p, s.interpolation);
      if (c[3] > 0.0) {
        const std::array<double, 3> rgb{c[0] / c[3], c[1] / c[3], c[2] / c[3]};
        add(ctx.shadeSample(rgb, p, ray.direction, t, s.shading), c[3] * h);
      }
    } else if (s.classification == Classification::Post) {
      const double value = ctx.value(p);
      const std::array<double, 4> e = evaluateTransferFunction(s.transferFunction, value);
      double tau = e[3];
      std::array<double, 3> rgb{e[0], e[1], e[2]};
      if (!s.gradientOpacity.empty() || !s.widgets.empty()) {
        const double g = glm::length(ctx.gradientWorld(p));
        if (!s.gradientOpacity.empty() && tau > 0.0) tau *= gradientOpacityFactor(s.gradientOpacity, g);
        const std::array<double, 4> w = s.widgets.evaluate(value, g);  // premultiplied
        if (w[3] > 0.0) {
          for (size_t c = 0; c < 3; ++c) rgb[c] = (rgb[c] * tau + w[c]) / (tau + w[3]);
          tau += w[3];
        }
      }
      if (tau > 0.0) add(ctx.shadeSample(rgb, p, ray.direction, t, s.shading), tau * h);
    } else {
      // Pre-integrated: the segment from the previous sample (front) to this one (back), shaded
      // with the gradient here and depth-shaded at t_k, as raycast.comp does.
      const double back = ctx.value(p);
      if (haveFront) {
        const Segment seg = integrateSegment(s.transferFunction, front, back, h, ctx.options.preintegrationSubsteps);
        if (seg.opticalDepth > 0.0) {
          const double alpha = opacityOf(seg.opticalDepth);
          const std::array<double, 3> rgb{seg.premultipliedRgb[0] / alpha, seg.premultipliedRgb[1] / alpha,
                                          seg.premultipliedRgb[2] / alpha};
          add(ctx.shadeSample(rgb, p, ray.direction, t, s.shading), seg.opticalDepth);
        }
      }
      front = back;
      haveFront = true;
    }
    if (transmittance < s.earlyTerminationTransmittance) break;
  }
  const auto& bg = s.background;
  return {color[0] + transmittance * bg[0], color[1] + transmittance * bg[1], color[2] + transmittance * bg[2],
          opacityOf(depth)};
}

namespace {

// The bracket of an iso crossing: [lo, hi] with v(lo) below the iso value and v(hi) at or above.
struct IsoBracket {
  double lo = 0.0, hi = 0.0, vLo = 0.0, vHi = 0.0;
};

// The search between two points a < b whose values lie below the iso value (render_settings.h):
// halving front to back down to max(r, (b - a) / kIsoSearchSplit); the first midpoint at or
// above the iso value ends the bracket. Every part is searched (the GPU drops those its bounds
// rule out, which contain no such midpoint).
std::optional<IsoBracket> searchIso(const MarchContext& ctx, const RaySpan& ray, double a, double va, double b, double vb) {
  const double iso = ctx.settings.isoValue;
  const double shortest = std::max(ctx.settings.isoRefineStepMm, (b - a) / kIsoSearchSplit);
  // Right ends and values, front to back: the GPU's stack (AF_ISO_SEARCH_DEPTH).
  std::array<std::pair<double, double>, AF_ISO_SEARCH_DEPTH> ends;
  ends[0] = {b, vb};
  size_t top = 1;
  while (top > 0) {
    const auto [end, vEnd] = ends[top - 1];
    if (end - a <= shortest || top == ends.size()) {
      a = end;
      va = vEnd;
      --top;
      continue;
    }
    const double m = 0.5 * (a + end), vm = ctx.value(ray.voxelAt(m));
    if (vm >= iso) return IsoBracket{a, m, va, vm};
    ends[top++] = {m, vm};
  }
  return std::nullopt;
}

}  // namespace

std::array<double, 4> marchIso(const MarchContext& ctx, const RaySpan& ray, int64_t& samples) {
  const VolumeRenderSettings& s = ctx.settings;
  const double iso = s.isoValue;
  const int steps = ctx.options.convergedIso ? kConvergedBisectionSteps : s.bisectionSteps;
  const bool search = s.isoRefineStepMm > 0.0 && !ray.empty();
  // The points in order: with the search the ray's entry, the lattice samples, with the search
  // its exit. The first at or above the iso value is the hit, bisected against the point before
  // it; with the search, the pair before it (both below) is searched first.
  std::vector<double> points;
  if (search) points.push_back(ray.tEnter);
  for (int64_t k = ray.kFirst; k <= ray.kLast; ++k) points.push_back(ray.lattice.position(k));
  if (search) points.push_back(ray.tExit);
  double previous = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    const double t = points[i];
    const double value = ctx.value(ray.voxelAt(t));
    ++samples;
    std::optional<IsoBracket> bracket;
    if (value >= iso) {
      if (i == 0) {  // the first point: the hit itself
        const std::array<double, 3> rgb = ctx.shadeSample(s.surfaceRgb, ray.voxelAt(t), ray.direction, t, true);
        return {rgb[0], rgb[1], rgb[2], 1.0};
      }
      bracket = IsoBracket{points[i - 1], t, previous, value};
    } else if (search && i > 0) {
      bracket = searchIso(ctx, ray, points[i - 1], previous, t, value);
    }
    if (bracket) {
      // Bisection of the bracket, then the secant through its end values.
      double lo = bracket->lo, hi = bracket->hi, vLo = bracket->vLo, vHi = bracket->vHi;
      for (int b = 0; b < steps; ++b) {
        const double mid = 0.5 * (lo + hi);
        const double vm = ctx.value(ray.voxelAt(mid));
        if (vm >= iso) {
          hi = mid;
          vHi = vm;
        } else {
          lo = mid;
          vLo = vm;
        }
      }
      const double tHit = vHi > vLo ? lo + (hi - lo) * std::clamp((iso - vLo) / (vHi - vLo), 0.0, 1.0) : hi;
      const std::array<double, 3> rgb = ctx.shadeSample(s.surfaceRgb, ray.voxelAt(tHit), ray.direction, tHit, true);
      return {rgb[0], rgb[1], rgb[2], 1.0};
    }
    previous = value;
  }
  return {s.background[0], s.background[1], s.background[2], 0.0};
}

double marchScalar(const MarchContext& ctx, const RaySpan& ray, int64_t& samples) {
  const VolumeRenderSettings& s = ctx.settings;
  const CompositeMode mode = s.mode;
  double scalar = mode == CompositeMode::Mip ? -kInf : (mode == CompositeMode::MinIp ? kInf : 0.0);
  // Closest-vessel projection (composite.glsl cvpAdd/cvpEnd): the pending candidate is the
  // previous sample when it reached the threshold; it is the answer once a sample does not
  // exceed it, or at the ray's end (a rise to the last sample makes that sample the maximum).
  double best = -kInf;
  bool pending = false;
  double candidate = 0.0;
  for (int64_t k = ray.kFirst; k <= ray.kLast; ++k) {
    const double value = ctx.value(ray.voxelAt(ray.lattice.position(k)));
    ++samples;
    switch (mode) {
      case CompositeMode::Mip: scalar = std::max(scalar, value); break;
      case CompositeMode::MinIp: scalar = std::min(scalar, value); break;
      case CompositeMode::XrayAverage: scalar += value; break;
      case CompositeMode::XraySum:
        scalar += std::max(0.0, s.attenuation.muPerValue * value + s.attenuation.muOffset) * ray.lattice.stepMm();
        break;
      case CompositeMode::Cvp:
        if (pending && candidate >= value) return candidate;
        best = std::max(best, value);
        pending = value >= s.cvpThreshold;
        candidate = value;
        break;
      default: break;
    }
  }
  if (mode == CompositeMode::Cvp) return pending ? candidate : best;
  if (mode == CompositeMode::XrayAverage && !ray.empty()) scalar /= double(ray.kLast - ray.kFirst + 1);
  return scalar;
}

}  // namespace af::render::reference

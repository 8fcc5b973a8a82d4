#include "analysis/cross_section.h"

#include <algorithm>
#include <cmath>

#include "analysis/blurred_disk.h"
#include "analysis/field_sampler.h"
#include "segmentation/parallel.h"

namespace af::analysis {

namespace {

struct RawSection {
  CrossSection cs;
  double interpolationVarianceMm2 = 0.0;  // what trilinear sampling adds to the edge's width
  double r25 = -1.0, r75 = -1.0;  // mean crossing radii at 25 % and 75 % (-1: not on every ray)
  double medianDiameter = 0.0;
};

class Sampler {
 public:
  Sampler(const Volume& field, const CrossSectionOptions& o) : field_(field), values_(field), o_(o) {
    const Vec3 sp = field.spacingMm();
    minSpacing_ = std::min({sp.x, sp.y, sp.z});
    stepMm_ = o.stepVoxels * minSpacing_;
  }

  // Crossings of one ray: the first radius below each level (0.75, 0.5, 0.25), -1 if none.
  void ray(const Vec3& centreMm, const Vec3& dirMm, double out[3]) const {
    const Mat4& vfw = field_.voxelFromWorld();
    const Vec3 c = transformPoint(vfw, centreMm), dv = transformVector(vfw, dirMm);
    const double levels[3] = {0.75, 0.5, 0.25};
    out[0] = out[1] = out[2] = -1.0;
    double prev = values_.trilinear(c);
    int next = 0;
    if (prev < levels[0]) next =  // the centre is below a level already: no crossing for it
        prev < levels[1] ? (prev < levels[2] ? 3 : 2) : 1;
    const int steps = int(o_.maxRadiusMm / stepMm_);
    for (int s = 1; s <= steps && next < 3; ++s) {
      const double v = values_.trilinear(c + (double(s) * stepMm_) * dv);
      while (next < 3 && v < levels[next]) {
        const double w = (prev - levels[next]) / (prev - v);
        out[next] = (double(s - 1) + w) * stepMm_;
        ++next;
      }
      prev = v;
    }
  }

  double centre(const Vec3& p) const {
    return values_.atWorld(p);
  }

  RawSection measure(Vec3& centreMm, const Vec3& tangent, bool recentre) const {
    Vec3 a = std::abs(tangent.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    const Vec3 u = glm::normalize(glm::cross(tangent, a)), w = glm::cross(tangent, u);
    const int k = o_.rays, half = k / 2;
    std::vector<double> r(size_t(k) * 3);
    RawSection out;
    // Linear interpolation between samples h apart widens an edge as a kernel of variance
    // h^2 / 6 would (measured: a 0.29 mm edge reads 0.35 mm at 0.5 mm voxels); along a ray of
    // direction e through a grid of spacings h_a, sum_a (e_a h_a)^2 / 6, averaged over the rays.
    double interpolationVariance = 0.0;
    const Vec3 sp = field_.spacingMm();
    std::vector<Vec3> dirs(static_cast<size_t>(k));  // the rays' directions, once per point
    for (int i = 0; i < k; ++i) {
      const double angle = 2.0 * kPi * double(i) / double(k);
      const Vec3 e = dirs[size_t(i)] = std::cos(angle) * u + std::sin(angle) * w;
      interpolationVariance += (e.x * e.x * sp.x * sp.x + e.y * e.y * sp.y * sp.y + e.z * e.z * sp.z * sp.z) / 6.0;
    }
    interpolationVariance /= double(k);
    for (int iteration = 0; iteration < (recentre ? 3 : 1); ++iteration) {
      for (int i = 0; i < k; ++i) ray(centreMm, dirs[size_t(i)], &r[size_t(i) * 3]);
      std::vector<double> diameters;
      Vec3 shift(0.0);
      int pairs = 0;
      for (int i = 0; i < half; ++i) {
        const double ra = r[size_t(i) * 3 + 1], rb = r[size_t(i + half) * 3 + 1];
        if (ra < 0.0 || rb < 0.0) continue;
        diameters.push_back(ra + rb);
        shift += 0.5 * (ra - rb) * dirs[size_t(i)];
        ++pairs;
      }
      out = RawSection{};
      out.interpolationVarianceMm2 = interpolationVariance;
      out.cs.peak = centre(centreMm);
      if (out.cs.peak < 0.5) {
        if (recentre) peakCentre(centreMm, u, w);
        out.cs.peak = discMean(centreMm, u, w);
        return out;
      }
      if (pairs < 2) return out;
      std::vector<double> sorted = diameters;
      std::nth_element(sorted.begin(), sorted.begin() + ptrdiff_t(sorted.size() / 2), sorted.end());
      const double median = sorted[sorted.size() / 2];
      double sum = 0.0, rsum = 0.0, r25 = 0.0, r75 = 0.0;
      int used = 0, r25n = 0, r75n = 0;
      Vec3 inlierShift(0.0);
      out.cs.minDiameterMm = *std::min_element(diameters.begin(), diameters.end());
      out.cs.maxDiameterMm = *std::max_element(diameters.begin(), diameters.end());
      for (int i = 0; i < half; ++i) {
        const double ra = r[size_t(i) * 3 + 1], rb = r[size_t(i + half) * 3 + 1];
        if (ra < 0.0 || rb < 0.0 || ra + rb < 0.5 * median || ra + rb > 1.5 * median) continue;
        sum += ra + rb;
        rsum += ra + rb;
        ++used;
        inlierShift += 0.5 * (ra - rb) * dirs[size_t(i)];
        for (int j : {i, i + half}) {
          if (r[size_t(j) * 3 + 2] >= 0.0) r25 += r[size_t(j) * 3 + 2], ++r25n;
          if (r[size_t(j) * 3 + 0] >= 0.0) r75 += r[size_t(j) * 3 + 0], ++r75n;
        }
      }
      out.cs.wallFound = used >= 2;
      out.cs.meanDiameterMm = used ? sum / used : median;
      out.cs.wallRadiusMm = 0.5 * (used ? rsum / used : median);
      out.medianDiameter = median;
      if (r25n == 2 * used && used > 0) out.r25 = r25 / r25n;
      if (r75n == 2 * used && used > 0) out.r75 = r75 / r75n;
      if (!recentre || iteration == 2 || used == 0) break;
      Vec3 move = inlierShift / double(used);
      const double limit = 0.5 * out.cs.wallRadiusMm;
      if (glm::length(move) > limit) move *= limit / glm::length(move);
      if (glm::length(move) < 0.01 * minSpacing_) break;
      centreMm += move;
    }
    return out;
  }

  // A vessel below half contrast has no wall to centre on: the contrast-weighted centroid of
  // the normal plane within 2.5 voxels (weights f - 0.1 above 0.1, so that background noise
  // does not pull it), twice, on a grid of half a voxel (such a vessel's profile is more than a
  // voxel wide; a quarter-voxel grid cost four times as much for the same diameters within
  // 0.7 % on the tree phantoms' sub-2-voxel branches).
  void peakCentre(Vec3& centreMm, const Vec3& u, const Vec3& w) const {
    for (int iteration = 0; iteration < 2; ++iteration) {
      Vec3 sum(0.0);
      double weight = 0.0;
      const double reach = 2.5 * minSpacing_, h = 0.5 * minSpacing_;
      for (double a = -reach; a <= reach; a += h)
        for (double b = -reach; b <= reach; b += h) {
          if (a * a + b * b > reach * reach) continue;
          const Vec3 p = centreMm + a * u + b * w;
          const double wt = centre(p) - 0.1;
          if (wt <= 0.0) continue;
          sum += wt * (a * u + b * w);
          weight += wt;
        }
      if (weight <= 0.0) return;
      Vec3 move = sum / weight;
      if (glm::length(move) > minSpacing_) move *= minSpacing_ / glm::length(move);
      centreMm += move;
    }
  }

  // Mean of the field over a disc of 0.35 voxel in the normal plane: the centre contrast with
  // less of the noise (the profile's curvature over that disc costs < 1 % for R >= sigma).
  double discMean(const Vec3& centreMm, const Vec3& u, const Vec3& w) const {
    double sum = centre(centreMm);
    int n = 1;
    for (int i = 0; i < 6; ++i) {
      const double angle = kPi * double(i) / 3.0;
      sum += centre(centreMm + 0.35 * minSpacing_ * (std::cos(angle) * u + std::sin(angle) * w));
      ++n;
    }
    return sum / n;
  }

  double minSpacing() const { return minSpacing_; }

 private:
  const Volume& field_;
  const FieldSampler values_;
  const CrossSectionOptions& o_;
  double minSpacing_ = 1.0, stepMm_ = 0.2;
};

void smoothInterior(std::vector<Vec3>& p, int passes) {
  for (int pass = 0; pass < passes && p.size() > 2; ++pass) {
    std::vector<Vec3> q = p;
    for (size_t i = 1; i + 1 < p.size(); ++i) q[i] = 0.25 * (p[i - 1] + 2.0 * p[i] + p[i + 1]);
    p.swap(q);
  }
}

}  // namespace

Result<VesselMeasures> measureCrossSections(const Volume& field, CentrelineGraph& graph, const CrossSectionOptions& o) {
  if (field.voxelCount() <= 0 || field.bytes().size() != size_t(field.voxelCount()) * field.voxelSize())
    return makeError(ErrorCode::InvalidArgument, "cross sections: the wall field is empty");
  if (o.rays < 8 || o.rays % 2 || !(o.stepVoxels > 0.0 && o.stepVoxels <= 1.0) || !(o.maxRadiusMm > 0.0))
    return makeError(ErrorCode::InvalidArgument, "cross sections: rays must be even and >= 8, the step in (0, 1] voxel and "
                                                 "the maximum radius positive");
  const Sampler sampler(field, o);
  std::vector<std::vector<RawSection>> raw(graph.segments.size());
  seg::parallelChunks(int64_t(graph.segments.size()), 1, seg::resolveThreads(o.threads), [&](int64_t begin, int64_t end) {
    for (int64_t s = begin; s < end; ++s) {
      CentrelineSegment& segment = graph.segments[size_t(s)];
      smoothInterior(segment.pointsMm, 3);
      const size_t n = segment.pointsMm.size();
      std::vector<Vec3> original = segment.pointsMm;
      raw[size_t(s)].resize(n);
      for (size_t i = 0; i < n; ++i) {
        const Vec3 ahead = original[std::min(n - 1, i + 2)], behind = original[i >= 2 ? i - 2 : 0];
        Vec3 t = ahead - behind;
        if (glm::length(t) <= 0.0) t = Vec3(0, 0, 1);
        // Interior points and tree ends move onto the lumen's centre; branch points stay, so
        // the segments meeting there keep sharing them (ends are updated on their node below).
        const bool free = (i > 0 && i + 1 < n) || (i == 0 && graph.nodes[size_t(segment.fromNode)].kind == NodeKind::End) ||
                          (i + 1 == n && graph.nodes[size_t(segment.toNode)].kind == NodeKind::End);
        raw[size_t(s)][i] = sampler.measure(segment.pointsMm[i], glm::normalize(t), free);
      }
    }
  });
  for (CentrelineSegment& segment : graph.segments) {
    if (graph.nodes[size_t(segment.fromNode)].kind == NodeKind::End) graph.nodes[size_t(segment.fromNode)].pointMm = segment.pointsMm.front();
    if (graph.nodes[size_t(segment.toNode)].kind == NodeKind::End) graph.nodes[size_t(segment.toNode)].pointMm = segment.pointsMm.back();
  }
  VesselMeasures m;
  std::vector<double> sigmas;
  for (const auto& segment : raw)
    for (const RawSection& r : segment) {
      if (!r.cs.wallFound || r.cs.peak < 0.9 || r.r25 <= 0.0 || r.r75 <= 0.0) continue;
      const double r50 = r.cs.wallRadiusMm;
      const double q = diskRadiusFromEdgeRatio((r.r25 - r.r75) / r50);
      if (q <= 0.0) continue;
      const double unit = tabulatedLevelRadius(q, 0.5);
      if (unit <= 0.0) continue;
      const double apparent = r50 / unit;
      const double variance = apparent * apparent - r.interpolationVarianceMm2;
      if (variance > 0.0) sigmas.push_back(std::sqrt(variance));
    }
  if (o.correctBlur && !sigmas.empty()) {
    std::nth_element(sigmas.begin(), sigmas.begin() + ptrdiff_t(sigmas.size() / 2), sigmas.end());
    m.psfSigmaMm = sigmas[sigmas.size() / 2];
    m.psfSamples = int(sigmas.size());
  }
  const double psf = m.psfSigmaMm;
  m.segments.resize(raw.size());
  for (size_t s = 0; s < raw.size(); ++s) {
    CentrelineSegment& segment = graph.segments[s];
    m.segments[s].resize(raw[s].size());
    for (size_t i = 0; i < raw[s].size(); ++i) {
      CrossSection cs = raw[s][i].cs;
      // The profile that was measured is the image's through the trilinear sampling: the
      // model's sigma is the point spread's and the sampling's together.
      const double sigma = psf > 0.0 ? std::sqrt(psf * psf + raw[s][i].interpolationVarianceMm2) : 0.0;
      if (cs.wallFound && sigma > 0.0) {
        const double q = diskRadiusFromLevelRadius(cs.wallRadiusMm / sigma, 0.5);
        const double factor = q > 0.0 ? q * sigma / cs.wallRadiusMm : 1.0;
        cs.meanDiameterMm *= factor, cs.minDiameterMm *= factor, cs.maxDiameterMm *= factor;
      } else if (!cs.wallFound && sigma > 0.0 && cs.peak > 0.02 && cs.peak < 0.5) {
        // Thinner than the blur: only the centre's contrast tells the calibre.
        const double d = 2.0 * sigma * std::sqrt(-2.0 * std::log(1.0 - cs.peak));
        cs.meanDiameterMm = cs.minDiameterMm = cs.maxDiameterMm = d;
      } else if (!cs.wallFound) {
        // No wall and no model: the distance transform's radius is all there is.
        cs.meanDiameterMm = cs.minDiameterMm = cs.maxDiameterMm = 2.0 * segment.radiusMm[i];
      }
      segment.radiusMm[i] = 0.5 * cs.meanDiameterMm;
      m.segments[s][i] = cs;
    }
  }
  return m;
}

}  // namespace af::analysis

#include "analysis/stenosis.h"

#include <algorithm>
#include <cmath>

namespace af::analysis {

namespace {

constexpr double kFwhmPerSigma = 2.3548200450309493;  // 2 sqrt(2 ln 2)

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::nth_element(v.begin(), v.begin() + ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

double voxelSizeInNormalPlaneMm(const Mat4& worldFromVoxel, const Vec3& tangent) {
  const double len = glm::length(tangent);
  double sum = 0.0;
  for (int a = 0; a < 3; ++a) {
    const Vec3 axis(worldFromVoxel[a]);
    const double h = glm::length(axis);
    const double t = len > 0.0 && h > 0.0 ? glm::dot(axis, tangent) / (h * len) : 0.0;
    sum += h * h * (1.0 - t * t);
  }
  return std::sqrt(0.5 * sum);
}

std::vector<Stenosis> findStenoses(const CentrelineGraph& graph, const VesselMeasures& measures, const Mat4& worldFromVoxel,
                                   const StenosisOptions& o) {
  std::vector<Stenosis> out;
  for (size_t s = 0; s < graph.segments.size() && s < measures.segments.size(); ++s) {
    const CentrelineSegment& seg = graph.segments[s];
    const std::vector<CrossSection>& cs = measures.segments[s];
    const size_t n = seg.pointsMm.size();
    if (n < 5 || cs.size() != n) continue;
    std::vector<double> arc(n, 0.0);
    for (size_t i = 1; i < n; ++i) arc[i] = arc[i - 1] + glm::length(seg.pointsMm[i] - seg.pointsMm[i - 1]);
    std::vector<double> mean(n);
    for (size_t i = 0; i < n; ++i) mean[i] = cs[i].meanDiameterMm;
    const double healthy = median(mean);
    if (healthy <= 0.0) continue;
    // Smoothing over about one healthy radius.
    std::vector<double> smooth(n);
    for (size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      int count = 0;
      for (size_t j = 0; j < n; ++j)
        if (std::abs(arc[j] - arc[i]) <= 0.5 * healthy * 0.5) sum += mean[j], ++count;
      smooth[i] = sum / count;
    }
    const double endGuard = healthy;
    size_t i = 0;
    while (i < n) {
      if (!(smooth[i] < (1.0 - o.minDegreePercent / 100.0) * healthy)) {
        ++i;
        continue;
      }
      size_t a = i;
      while (i < n && smooth[i] < (1.0 - o.minDegreePercent / 100.0) * healthy) ++i;
      const size_t b = i - 1;  // run [a, b]
      const double gap = 0.5 * healthy, span = o.referenceLengthFactor * healthy;
      std::vector<double> before, after;
      for (size_t j = 0; j < n; ++j) {
        if (arc[j] < arc[a] - gap && arc[j] >= arc[a] - gap - span) before.push_back(mean[j]);
        if (arc[j] > arc[b] + gap && arc[j] <= arc[b] + gap + span) after.push_back(mean[j]);
      }
      const double pre = median(before), post = median(after);
      double ref = pre > 0.0 && post > 0.0 ? 0.5 * (pre + post) : std::max(pre, post);
      if (ref <= 0.0) ref = healthy;
      size_t throat = n;
      for (size_t j = a; j <= b; ++j) {
        if (arc[j] < endGuard || arc[n - 1] - arc[j] < endGuard) continue;
        if (throat == n || cs[j].minDiameterMm < cs[throat].minDiameterMm) throat = j;
      }
      if (throat == n) continue;
      Stenosis st;
      st.segment = seg.id;
      st.throatIndex = int(throat);
      st.minDiameterMm = cs[throat].minDiameterMm;
      st.referenceDiameterMm = ref;
      st.degreePercent = 100.0 * (1.0 - st.minDiameterMm / ref);
      st.locationMm = seg.pointsMm[throat];
      if (st.degreePercent < o.minDegreePercent) continue;
      st.voxelMm = voxelSizeInNormalPlaneMm(worldFromVoxel, seg.pointsMm[throat + 1] - seg.pointsMm[throat - 1]);
      st.resolutionMm = std::max(o.minResolvedDiameterVoxels * st.voxelMm, kFwhmPerSigma * measures.psfSigmaMm);
      st.belowResolution = st.referenceDiameterMm < st.resolutionMm;
      // Full width at half depth, on the smoothed mean diameter, interpolated between points.
      const double level = ref - 0.5 * (ref - smooth[throat]);
      size_t l = throat, r = throat;
      while (l > 0 && smooth[l - 1] < level) --l;
      while (r + 1 < n && smooth[r + 1] < level) ++r;
      double start = arc[l], stop = arc[r];
      if (l > 0 && smooth[l - 1] != smooth[l]) start -= (arc[l] - arc[l - 1]) * (level - smooth[l]) / (smooth[l - 1] - smooth[l]);
      if (r + 1 < n && smooth[r + 1] != smooth[r]) stop += (arc[r + 1] - arc[r]) * (level - smooth[r]) / (smooth[r + 1] - smooth[r]);
      st.lengthMm = stop - start;
      out.push_back(st);
    }
  }
  return out;
}

}  // namespace af::analysis

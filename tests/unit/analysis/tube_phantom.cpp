#include "unit/analysis/tube_phantom.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/rng.h"

namespace af::test {

namespace {

void blurAxis(std::vector<float>& a, const Dims3& d, int axis, double sigma) {
  if (sigma <= 0.0) return;
  const int radius = int(std::ceil(4.0 * sigma));
  std::vector<double> w(size_t(2 * radius + 1));
  double sum = 0.0;
  for (int r = -radius; r <= radius; ++r) sum += w[size_t(r + radius)] = std::exp(-0.5 * r * r / (sigma * sigma));
  for (double& x : w) x /= sum;
  const int64_t n = d[axis];
  const int64_t stride = axis == 0 ? 1 : axis == 1 ? d.x : d.x * d.y;
  std::vector<double> line(static_cast<size_t>(n)), out(static_cast<size_t>(n));
  for (int64_t base = 0; base < d.count(); ++base) {
    if ((base / stride) % n != 0) continue;  // the first voxel of each line along `axis`
    for (int64_t t = 0; t < n; ++t) line[size_t(t)] = a[size_t(base + t * stride)];
    for (int64_t t = 0; t < n; ++t) {
      double s = 0.0;
      for (int r = -radius; r <= radius; ++r) s += w[size_t(r + radius)] * line[size_t(std::clamp<int64_t>(t + r, 0, n - 1))];
      out[size_t(t)] = s;
    }
    for (int64_t t = 0; t < n; ++t) a[size_t(base + t * stride)] = float(out[size_t(t)]);
  }
}

}  // namespace

double distanceToPolyline(const std::vector<Vec3>& polyline, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t s = 0; s + 1 < polyline.size(); ++s) {
    const Vec3 a = polyline[s], b = polyline[s + 1], ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, glm::length(p - (a + t * ab)));
  }
  if (polyline.size() == 1) best = glm::length(p - polyline[0]);
  return best;
}

std::vector<Vec3> arcPolyline(const Vec3& startMm, const Vec3& direction, const Vec3& bendTowards, double lengthMm,
                              double radiusOfCurvatureMm, double stepMm) {
  const Vec3 t = glm::normalize(direction);
  const Vec3 n = glm::normalize(bendTowards - glm::dot(bendTowards, t) * t);
  const int count = std::max(2, int(std::ceil(lengthMm / stepMm)) + 1);
  std::vector<Vec3> points;
  for (int i = 0; i < count; ++i) {
    const double s = lengthMm * double(i) / double(count - 1);
    if (radiusOfCurvatureMm <= 0.0) {
      points.push_back(startMm + s * t);
    } else {
      const double a = s / radiusOfCurvatureMm;
      points.push_back(startMm + radiusOfCurvatureMm * (std::sin(a) * t + (1.0 - std::cos(a)) * n));
    }
  }
  return points;
}

TreePhantom diameterTreePhantom(bool curved, double psfSigmaVoxels, uint64_t seed) {
  TreePhantom t;
  t.spec.dims = Dims3{130, 84, 40};
  t.spec.spacingMm = 0.5;
  t.spec.background = 100.0;
  t.spec.lumen = 1100.0;
  t.spec.psfSigmaVoxels = psfSigmaVoxels;
  t.spec.noiseSigma = 30.0;
  t.spec.seed = seed;
  t.branchRadiiMm = {2.0, 1.0, 0.75, 0.5, 0.4};
  t.trunk = arcPolyline(Vec3(-2.0, t.trunkY, 10.0), Vec3(1, 0, 0), Vec3(0, 1, 0), 70.0, 0.0, 0.5);
  t.spec.tubes.push_back({t.trunk, std::vector<double>(t.trunk.size(), t.trunkRadiusMm)});
  for (size_t b = 0; b < t.branchRadiiMm.size(); ++b) {
    const Vec3 start(8.0 + 11.0 * double(b), t.trunkY, 10.0);
    std::vector<Vec3> axis = arcPolyline(start, Vec3(0, 1, 0), Vec3(1, 0, 0), 28.0, curved ? 20.0 : 0.0, 0.25);
    t.branches.push_back(axis);
    t.spec.tubes.push_back({axis, std::vector<double>(axis.size(), t.branchRadiiMm[b])});
  }
  return t;
}

bool diameterSamplePoint(const TreePhantom& t, int b, const Vec3& p) {
  if (b < 0) {
    if (p.x < 4.0 || p.x > 60.0) return false;
    for (size_t b2 = 0; b2 < t.branches.size(); ++b2)
      if (std::abs(p.x - t.branches[b2].front().x) < t.branchRadiiMm[b2] + 2.0) return false;
    return true;
  }
  const double r = t.branchRadiiMm[size_t(b)];
  return std::abs(p.y - t.trunkY) > t.trunkRadiusMm + 3.0 * r + 1.5 && glm::length(p - t.branches[size_t(b)].back()) > 2.0 * r + 2.0;
}

Volume makeTubePhantom(const TubePhantomSpec& spec) {
  const Dims3& d = spec.dims;
  const double h = spec.spacingMm;
  // Coverage of each voxel by the lumen: the share of kSub^3 sub-voxel sample points inside
  // (the voxel's own box filter, which, like any blur, moves a curved wall inwards).
  constexpr int kSub = 4;
  const Dims3 fine{d.x * kSub, d.y * kSub, d.z * kSub};
  const double fh = h / kSub;
  std::vector<uint8_t> inside(size_t(fine.count()), 0);
  // Sub-sample I along an axis sits at ((I + 0.5) / kSub - 0.5) voxels.
  auto stampFine = [&](const Vec3& lo, const Vec3& hi, const auto& isInside) {
    int64_t l[3], u[3];
    for (int a = 0; a < 3; ++a) {
      l[a] = std::max<int64_t>(0, int64_t(std::floor((lo[a] + 0.5 * h) / fh - 0.5)));
      u[a] = std::min<int64_t>(fine[a] - 1, int64_t(std::ceil((hi[a] + 0.5 * h) / fh - 0.5)));
    }
    for (int64_t k = l[2]; k <= u[2]; ++k)
      for (int64_t j = l[1]; j <= u[1]; ++j)
        for (int64_t i = l[0]; i <= u[0]; ++i) {
          const size_t idx = size_t(i + fine.x * (j + fine.y * k));
          if (inside[idx]) continue;
          const Vec3 p = (Vec3(double(i), double(j), double(k)) + Vec3(0.5)) * fh - Vec3(0.5 * h);
          if (isInside(p)) inside[idx] = 1;
        }
  };
  for (const TubeSpec& tube : spec.tubes)
    for (size_t s = 0; s + 1 < tube.pointsMm.size(); ++s) {
      const Vec3 a = tube.pointsMm[s], b = tube.pointsMm[s + 1];
      const double ra = tube.radiiMm[s], rb = tube.radiiMm[s + 1];
      const double reach = std::max(ra, rb) + fh;
      stampFine(glm::min(a, b) - Vec3(reach), glm::max(a, b) + Vec3(reach), [&](const Vec3& p) {
        const Vec3 ab = b - a;
        const double len2 = glm::dot(ab, ab);
        const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
        return glm::length(p - (a + t * ab)) < ra + t * (rb - ra);
      });
    }
  for (const SphereSpec& sp : spec.spheres)
    stampFine(sp.centerMm - Vec3(sp.radiusMm + fh), sp.centerMm + Vec3(sp.radiusMm + fh),
              [&](const Vec3& p) { return glm::length(p - sp.centerMm) < sp.radiusMm; });
  std::vector<float> coverage(size_t(d.count()), 0.0f);
  for (int64_t k = 0; k < fine.z; ++k)
    for (int64_t j = 0; j < fine.y; ++j)
      for (int64_t i = 0; i < fine.x; ++i)
        if (inside[size_t(i + fine.x * (j + fine.y * k))])
          coverage[size_t(i / kSub + d.x * (j / kSub + d.y * (k / kSub)))] += 1.0f / float(kSub * kSub * kSub);
  for (int axis = 0; axis < 3; ++axis) blurAxis(coverage, d, axis, spec.psfSigmaVoxels);
  auto created = Volume::create(d, VoxelType::Float32, Volume::axisAlignedWorldFromVoxel(Vec3(h), Vec3(0.0)));
  Volume v = std::move(created).value();
  float* out = v.data<float>();
  for (int64_t i = 0; i < d.count(); ++i) {
    const double noise = spec.noiseSigma > 0.0 ? spec.noiseSigma * sim::normalPairFromBits(sim::hashIndex(spec.seed, uint64_t(i))).x : 0.0;
    out[i] = float(spec.background + (spec.lumen - spec.background) * coverage[size_t(i)] + noise);
  }
  return v;
}

}  // namespace af::test

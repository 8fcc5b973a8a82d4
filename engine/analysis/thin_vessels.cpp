#include "analysis/thin_vessels.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "analysis/field_sampler.h"
#include "segmentation/parallel.h"

namespace af::analysis {

namespace {

constexpr uint8_t kOpen = 0, kVessel = 1, kRejected = 2, kQueued = 3;
// Background samples for the noise: every kNoiseStride-th voxel (a prime: no aliasing with the
// grid's rows) that is unlabelled and within this share of the contrast of the background.
constexpr int64_t kNoiseStride = 211;
constexpr double kBackgroundBand = 0.25;
constexpr double kHalfSqrt2 = 0.70710678118654752;
constexpr double kBinomial[3] = {1.0, 2.0, 1.0};

// Eigenvalues of a symmetric 3x3 matrix, largest first (closed form, Smith 1961).
void symmetricEigenvalues(const double a[3][3], double out[3]) {
  const double p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
  const double q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
  if (p1 <= 1e-30 * (q * q + 1e-30)) {
    out[0] = a[0][0], out[1] = a[1][1], out[2] = a[2][2];
    std::sort(out, out + 3, [](double x, double y) { return x > y; });
    return;
  }
  const double d0 = a[0][0] - q, d1 = a[1][1] - q, d2 = a[2][2] - q;
  const double p = std::sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1) / 6.0);
  const double b00 = d0 / p, b11 = d1 / p, b22 = d2 / p, b01 = a[0][1] / p, b02 = a[0][2] / p, b12 = a[1][2] / p;
  const double det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
  const double phi = std::acos(std::clamp(0.5 * det, -1.0, 1.0)) / 3.0;
  out[0] = q + 2.0 * p * std::cos(phi);
  out[2] = q + 2.0 * p * std::cos(phi + 2.0 * kPi / 3.0);
  out[1] = 3.0 * q - out[0] - out[2];
}

// Unit eigenvector of a symmetric 3x3 matrix for its eigenvalue l, which must be simple: the
// largest cross product of two rows of a - l I.
Vec3 eigenvector(const double a[3][3], double l) {
  const Vec3 r0(a[0][0] - l, a[0][1], a[0][2]), r1(a[1][0], a[1][1] - l, a[1][2]), r2(a[2][0], a[2][1], a[2][2] - l);
  Vec3 best = glm::cross(r0, r1);
  for (const Vec3& c : {glm::cross(r0, r2), glm::cross(r1, r2)})
    if (glm::dot(c, c) > glm::dot(best, best)) best = c;
  const double len = glm::length(best);
  return len > 0.0 ? best / len : Vec3(1, 0, 0);
}

// Trilinear in a 3^3 patch r[z][y][x] centred on (1, 1, 1), at an offset within one voxel.
double patchAt(const double r[3][3][3], const Vec3& offset) {
  const Vec3 p = glm::clamp(offset + Vec3(1.0), Vec3(0.0), Vec3(2.0));
  const int x0 = std::min(1, int(p.x)), y0 = std::min(1, int(p.y)), z0 = std::min(1, int(p.z));
  const double wx = p.x - x0, wy = p.y - y0, wz = p.z - z0;
  auto row = [&](int z, int y) { return r[z][y][x0] + wx * (r[z][y][x0 + 1] - r[z][y][x0]); };
  const double c0 = row(z0, y0) + wy * (row(z0, y0 + 1) - row(z0, y0));
  const double c1 = row(z0 + 1, y0) + wy * (row(z0 + 1, y0 + 1) - row(z0 + 1, y0));
  return c0 + wz * (c1 - c0);
}

// The criterion of thin_vessels.h on a field stored as T (physical = slope * stored + intercept).
template <typename T>
class RidgeTest {
 public:
  RidgeTest(const Volume& field, double threshold, const ThinVesselOptions& o)
      : d_(field.dims()), data_(field.data<T>()), slope_(field.rescaleSlope()), intercept_(field.rescaleIntercept()),
        threshold_(threshold), tubeRatio_(o.tubeRatio), axisRatio_(o.axisRatio) {}

  // The binomial-smoothed field at a voxel (edges clamped).
  double smoothedAt(int64_t v) const {
    const int64_t i = v % d_.x, j = v / d_.x % d_.y, k = v / (d_.x * d_.y);
    double sum = 0.0;
    if (i < 1 || j < 1 || k < 1 || i + 1 >= d_.x || j + 1 >= d_.y || k + 1 >= d_.z) {
      for (int c = -1; c <= 1; ++c)
        for (int b = -1; b <= 1; ++b)
          for (int a = -1; a <= 1; ++a) sum += kBinomial[c + 1] * kBinomial[b + 1] * kBinomial[a + 1] * stored(i + a, j + b, k + c);
    } else {
      for (int c = -1; c <= 1; ++c)
        for (int b = -1; b <= 1; ++b) {
          const T* row = data_ + v + d_.x * (b + d_.y * c);
          sum += kBinomial[c + 1] * kBinomial[b + 1] * (double(row[-1]) + 2.0 * double(row[0]) + double(row[1]));
        }
    }
    return slope_ * sum / 64.0 + intercept_;
  }

  bool passes(int64_t v) const {
    // Below the threshold at v itself (most candidates: the partial-volume edge of the lumen
    // the selection has already): no need for the rest.
    if (!(smoothedAt(v) > threshold_)) return false;
    // The field over 5^3 voxels, smoothed separably onto the 3^3 around v.
    double p[5][5][5], sx[5][5][3], sy[5][3][3], r[3][3][3];
    loadPatch(v, p);
    for (int c = 0; c < 5; ++c)
      for (int b = 0; b < 5; ++b)
        for (int a = 0; a < 3; ++a) sx[c][b][a] = p[c][b][a] + 2.0 * p[c][b][a + 1] + p[c][b][a + 2];
    for (int c = 0; c < 5; ++c)
      for (int b = 0; b < 3; ++b)
        for (int a = 0; a < 3; ++a) sy[c][b][a] = sx[c][b][a] + 2.0 * sx[c][b + 1][a] + sx[c][b + 2][a];
    const double scale = slope_ / 64.0;
    for (int c = 0; c < 3; ++c)
      for (int b = 0; b < 3; ++b)
        for (int a = 0; a < 3; ++a) r[c][b][a] = scale * (sy[c][b][a] + 2.0 * sy[c + 1][b][a] + sy[c + 2][b][a]) + intercept_;
    const double centre = r[1][1][1];
    double h[3][3];
    h[0][0] = r[1][1][2] - 2.0 * centre + r[1][1][0];
    h[1][1] = r[1][2][1] - 2.0 * centre + r[1][0][1];
    h[2][2] = r[2][1][1] - 2.0 * centre + r[0][1][1];
    h[0][1] = h[1][0] = 0.25 * (r[1][2][2] - r[1][0][2] - r[1][2][0] + r[1][0][0]);
    h[0][2] = h[2][0] = 0.25 * (r[2][1][2] - r[0][1][2] - r[2][1][0] + r[0][1][0]);
    h[1][2] = h[2][1] = 0.25 * (r[2][2][1] - r[0][2][1] - r[2][0][1] + r[0][0][1]);
    // The trace is l1 + l2 + l3 <= (1 + tubeRatio - axisRatio) l3: where that factor is
    // positive a ridge needs a negative trace (the partial-volume edge, convex, has not).
    if (1.0 + tubeRatio_ - axisRatio_ > 0.0 && h[0][0] + h[1][1] + h[2][2] >= 0.0) return false;
    double l[3];
    symmetricEigenvalues(h, l);
    if (!(l[2] < 0.0 && l[1] <= tubeRatio_ * l[2])) return false;
    if (l[0] > axisRatio_ * -l[2]) return false;
    // The core of the ridge only: a maximum across the tube (in the plane normal to the
    // eigenvector of l1, its axis), in four directions one voxel either side, so that two
    // thin vessels side by side stay two lines instead of one broad blob.
    const Vec3 axis = eigenvector(h, l[0]);
    const Vec3 u = glm::normalize(glm::cross(axis, std::abs(axis.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
    const Vec3 w = glm::cross(axis, u);
    for (const Vec3& e : {u, w, kHalfSqrt2 * (u + w), kHalfSqrt2 * (u - w)})
      if (patchAt(r, e) > centre || patchAt(r, -e) > centre) return false;
    return true;
  }

 private:
  double stored(int64_t i, int64_t j, int64_t k) const {
    i = std::clamp<int64_t>(i, 0, d_.x - 1), j = std::clamp<int64_t>(j, 0, d_.y - 1), k = std::clamp<int64_t>(k, 0, d_.z - 1);
    return double(data_[i + d_.x * (j + d_.y * k)]);
  }

  // Stored values of the 5^3 voxels around v, p[z][y][x]; rows read directly away from the edges.
  void loadPatch(int64_t v, double p[5][5][5]) const {
    const int64_t i = v % d_.x, j = v / d_.x % d_.y, k = v / (d_.x * d_.y);
    if (i < 2 || j < 2 || k < 2 || i + 2 >= d_.x || j + 2 >= d_.y || k + 2 >= d_.z) {
      for (int c = 0; c < 5; ++c)
        for (int b = 0; b < 5; ++b)
          for (int a = 0; a < 5; ++a) p[c][b][a] = stored(i + a - 2, j + b - 2, k + c - 2);
      return;
    }
    for (int c = 0; c < 5; ++c)
      for (int b = 0; b < 5; ++b) {
        const T* row = data_ + (i - 2) + d_.x * ((j + b - 2) + d_.y * (k + c - 2));
        for (int a = 0; a < 5; ++a) p[c][b][a] = double(row[a]);
      }
  }

  Dims3 d_;
  const T* data_;
  double slope_, intercept_, threshold_, tubeRatio_, axisRatio_;
};

// Median and robust sigma (1.4826 median absolute deviation) of the smoothed field over the
// background sample.
template <typename T>
void backgroundNoise(const Volume& field, const uint8_t* labels, int threads, double& median, double& sigma) {
  const FieldSampler f(field);
  const RidgeTest<T> smoother(field, 0.0, ThinVesselOptions{});
  const int64_t samples = (field.voxelCount() + kNoiseStride - 1) / kNoiseStride, chunk = 1 << 14;
  std::vector<std::vector<double>> parts(size_t((samples + chunk - 1) / chunk));
  seg::parallelChunks(samples, chunk, threads, [&](int64_t begin, int64_t end) {
    std::vector<double>& out = parts[size_t(begin / chunk)];
    for (int64_t s = begin; s < end; ++s) {
      const int64_t v = s * kNoiseStride;
      if (labels[v] || std::abs(f.at(v)) >= kBackgroundBand) continue;
      out.push_back(smoother.smoothedAt(v));
    }
  });
  std::vector<double> values;
  for (const auto& p : parts) values.insert(values.end(), p.begin(), p.end());
  median = sigma = 0.0;
  if (values.empty()) return;
  auto mid = values.begin() + ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  median = *mid;
  for (double& x : values) x = std::abs(x - median);
  std::nth_element(values.begin(), mid, values.end());
  sigma = 1.4826 * *mid;
}

// The waves of candidates outwards from the labels (state: the labels' copy, 0/1 on entry).
template <typename T>
void growThinVessels(const Volume& field, uint8_t* state, const ThinVesselOptions& o, int threads, ThinVessels& t) {
  const Dims3& d = field.dims();
  const int64_t n = field.voxelCount();
  double median = 0.0;
  backgroundNoise<T>(field, state, threads, median, t.noiseSigma);
  t.threshold = std::max(median + o.noiseSigmas * t.noiseSigma, o.minContrast);
  const RidgeTest<T> ridge(field, t.threshold, o);
  // The 26 neighbours of v that are open (inside the grid, not yet queued or decided) join the
  // next wave of candidates.
  std::vector<int64_t> candidates, tested;
  std::vector<int64_t> offsets;  // the 26 neighbours in grid order, for voxels off the grid's edge
  for (int64_t c = -1; c <= 1; ++c)
    for (int64_t b = -1; b <= 1; ++b)
      for (int64_t a = -1; a <= 1; ++a)
        if (a || b || c) offsets.push_back(a + d.x * (b + d.y * c));
  auto queue = [&](int64_t nb) {
    if (state[nb] != kOpen) return;
    state[nb] = kQueued;
    candidates.push_back(nb);
  };
  auto queueNeighbours = [&](int64_t v) {
    const int64_t i = v % d.x, j = v / d.x % d.y, k = v / (d.x * d.y);
    if (i > 0 && j > 0 && k > 0 && i + 1 < d.x && j + 1 < d.y && k + 1 < d.z) {
      for (int64_t off : offsets) queue(v + off);
      return;
    }
    for (int64_t c = std::max<int64_t>(0, k - 1); c <= std::min(d.z - 1, k + 1); ++c)
      for (int64_t b = std::max<int64_t>(0, j - 1); b <= std::min(d.y - 1, j + 1); ++b)
        for (int64_t a = std::max<int64_t>(0, i - 1); a <= std::min(d.x - 1, i + 1); ++a)
          if (a != i || b != j || c != k) queue(a + d.x * (b + d.y * c));
  };
  for (int64_t v = 0; v < n; ++v) {
    if (v % 8 == 0 && v + 8 <= n) {  // labels are sparse: skip empty 8-byte words
      uint64_t word;
      std::memcpy(&word, state + v, 8);
      if (word == 0) {
        v += 7;
        continue;
      }
    }
    if (state[v] == kVessel) queueNeighbours(v);
  }
  std::vector<uint8_t> accepted;
  while (!candidates.empty()) {
    const std::vector<int64_t> wave = std::move(candidates);
    candidates.clear();
    accepted.assign(wave.size(), 0);
    seg::parallelChunks(int64_t(wave.size()), 256, threads, [&](int64_t begin, int64_t end) {
      for (int64_t c = begin; c < end; ++c) accepted[size_t(c)] = uint8_t(ridge.passes(wave[size_t(c)]));
    });
    for (size_t c = 0; c < wave.size(); ++c) state[wave[c]] = accepted[c] ? kVessel : kRejected;
    for (size_t c = 0; c < wave.size(); ++c)
      if (accepted[c]) {
        ++t.addedVoxels;
        queueNeighbours(wave[c]);
      }
    tested.insert(tested.end(), wave.begin(), wave.end());
  }
  t.testedVoxels = int64_t(tested.size());
  for (int64_t v : tested)
    if (state[v] != kVessel) state[v] = kOpen;
}

}  // namespace

Result<ThinVessels> addThinVessels(const Volume& field, const Volume& labels, const ThinVesselOptions& o) {
  if (labels.type() != VoxelType::UInt8) return makeError(ErrorCode::InvalidArgument, "thin vessels: the label map must be uint8");
  if (field.voxelCount() <= 0 || field.bytes().size() != size_t(field.voxelCount()) * field.voxelSize() ||
      labels.bytes().size() != size_t(labels.voxelCount()))
    return makeError(ErrorCode::InvalidArgument, "thin vessels: the field or the label map is empty");
  const Dims3& d = field.dims();
  if (labels.dims().x != d.x || labels.dims().y != d.y || labels.dims().z != d.z)
    return makeError(ErrorCode::InvalidArgument, "thin vessels: the label map and the wall field have different grids");
  if (!(o.noiseSigmas > 0.0) || !(o.minContrast >= 0.0 && o.minContrast < 1.0) || !(o.tubeRatio > 0.0 && o.tubeRatio <= 1.0) ||
      !(o.axisRatio >= 0.0))
    return makeError(ErrorCode::InvalidArgument, "thin vessels: the significance must be positive, the contrast floor in [0, 1), "
                                                 "the tube ratio in (0, 1] and the axis ratio not negative");
  const int threads = seg::resolveThreads(o.threads);
  ThinVessels t;
  t.labels = labels;
  uint8_t* state = t.labels.data<uint8_t>();
  // Labels as 0/1 (any non-zero is vessel); they are sparse: only non-zero 8-byte words are looked into.
  seg::parallelChunks(labels.voxelCount(), 1 << 20, threads, [&](int64_t begin, int64_t end) {
    for (int64_t v = begin; v < end; v += 8) {
      uint64_t word = 0;
      std::memcpy(&word, state + v, size_t(std::min<int64_t>(8, end - v)));
      if (word == 0) continue;
      for (int64_t x = v; x < std::min(end, v + 8); ++x) state[x] = state[x] ? kVessel : kOpen;
    }
  });
  switch (field.type()) {
    case VoxelType::UInt8: growThinVessels<uint8_t>(field, state, o, threads, t); break;
    case VoxelType::Int16: growThinVessels<int16_t>(field, state, o, threads, t); break;
    case VoxelType::UInt16: growThinVessels<uint16_t>(field, state, o, threads, t); break;
    case VoxelType::Float32: growThinVessels<float>(field, state, o, threads, t); break;
  }
  return t;
}

}  // namespace af::analysis

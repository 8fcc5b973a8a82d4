#include "segmentation/thresholds.h"

#include "segmentation/parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace af::seg {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::vector<double> smoothed(const std::vector<uint64_t>& h, double sigmaBins) {
  const int radius = int(std::ceil(3.0 * sigmaBins));
  std::vector<double> kernel(size_t(2 * radius + 1));
  for (int r = -radius; r <= radius; ++r) kernel[size_t(r + radius)] = std::exp(-0.5 * r * r / (sigmaBins * sigmaBins));
  const int n = int(h.size());
  std::vector<double> out(h.size(), 0.0);
  for (int b = 0; b < n; ++b) {
    double sum = 0.0, weight = 0.0;
    for (int r = -radius; r <= radius; ++r) {
      const int x = b + r;
      if (x < 0 || x >= n) continue;
      sum += kernel[size_t(r + radius)] * double(h[size_t(x)]);
      weight += kernel[size_t(r + radius)];
    }
    out[size_t(b)] = sum / weight;
  }
  return out;
}

// Parabolic refinement of a peak position, in bins.
double refinedPeak(const std::vector<double>& h, int b) {
  if (b <= 0 || b + 1 >= int(h.size())) return double(b);
  const double l = h[size_t(b - 1)], c = h[size_t(b)], r = h[size_t(b + 1)];
  const double den = l - 2.0 * c + r;
  return den < 0.0 ? double(b) + 0.5 * (l - r) / den : double(b);
}

// A tissue class ends where its count falls below this fraction of its mode (1.8 sigma for a
// Gaussian, 0.84 sigma past the top of a plateau such as cortical bone), and is a class of its own
// only when the histogram between it and the vessel mode dips below kValleyFraction of the
// vessel peak.
constexpr double kTissueEndFraction = 0.2;
constexpr double kValleyFraction = 0.5;
// A candidate class most of whose voxels lie within two voxels of a brighter one is the
// partial-volume edge of the brighter class.
constexpr double kPartialVolumeFraction = 0.5;

}  // namespace

Status validateThresholds(double lower, double upper) {
  if (!std::isfinite(lower) || !std::isfinite(upper))
    return makeError(ErrorCode::InvalidArgument, "thresholds must be finite (lower " + num(lower) + ", upper " + num(upper) + ")");
  if (lower > upper)
    return makeError(ErrorCode::InvalidArgument, "thresholds are in the wrong order: lower " + num(lower) +
                                                     " is above upper " + num(upper));
  return {};
}

Result<VesselThresholds> automaticThresholds(const Histogram& hist, double noiseSigma, const ThresholdOptions& o,
                                            const PartialVolumeTest* partialVolume) {
  if (!(o.selectionFraction > 0.0 && o.selectionFraction < 1.0))
    return makeError(ErrorCode::InvalidArgument, "automatic thresholds: the selection fraction must lie in (0, 1), not " +
                                                     num(o.selectionFraction));
  if (hist.total == 0 || hist.counts.empty())
    return makeError(ErrorCode::InvalidArgument, "automatic thresholds: the volume is empty");
  const int n = hist.bins();
  int occupied = 0;
  for (uint64_t c : hist.counts) occupied += c > 0;
  const int peak = int(std::max_element(hist.counts.begin(), hist.counts.end()) - hist.counts.begin());
  if (occupied <= 1)
    return makeError(ErrorCode::InvalidArgument, "automatic thresholds: the volume is constant (all values near " +
                                                     num(hist.binCenter(peak)) + "): there is no contrast to segment");
  const double w = hist.binWidth;
  auto valueAt = [&](double bin) { return hist.minValue + (bin + 0.5) * w; };
  VesselThresholds t;
  t.noiseSigma = std::max(std::isfinite(noiseSigma) ? noiseSigma : 0.0, 0.5 * w);
  const double sigmaBins = t.noiseSigma / w;
  const std::vector<double> hs = smoothed(hist.counts, std::max(1.0, sigmaBins));
  // Class ends are read on a lighter smoothing: smoothing by the full sigma would add its own
  // sqrt(2) broadening to the noise and push the bone guard needlessly high.
  const std::vector<double> fine = smoothed(hist.counts, std::max(1.0, 0.5 * sigmaBins));
  const int bg = int(std::max_element(hs.begin(), hs.end()) - hs.begin());
  t.backgroundValue = valueAt(refinedPeak(hs, bg));
  const double floorValue = t.backgroundValue + o.backgroundSigmas * t.noiseSigma;

  const int window = std::max(2, int(std::lround(2.0 * sigmaBins)));
  const double minMass = std::max(30.0, 2e-5 * double(hist.total));
  auto isMode = [&](int b) {
    const double v = hs[size_t(b)];
    for (int x = std::max(0, b - window); x <= std::min(n - 1, b + window); ++x)
      if (hs[size_t(x)] > v || (hs[size_t(x)] == v && x < b)) return false;
    double mass = 0.0;
    for (int x = std::max(0, b - window); x <= std::min(n - 1, b + window); ++x) mass += double(hist.counts[size_t(x)]);
    return mass >= minMass;
  };
  int vessel = -1;
  for (int b = n - 1; b >= 0 && hist.binCenter(b) > floorValue; --b)
    if (isMode(b)) {
      vessel = b;
      break;
    }
  if (vessel < 0)
    return makeError(ErrorCode::InvalidArgument,
                     "automatic thresholds: no contrast (vessel) mode above the background " + num(t.backgroundValue) +
                         " (noise sigma " + num(t.noiseSigma) + "): the volume shows no vessels; give --lower and --upper");
  t.vesselValue = valueAt(refinedPeak(hs, vessel));

  const double tissueLimit = t.backgroundValue + o.tissueContrastFraction * (t.vesselValue - t.backgroundValue);
  double guard = -std::numeric_limits<double>::infinity();
  for (int b = vessel - 1; b >= 0 && hist.binCenter(b) > floorValue; --b) {
    if (hist.binCenter(b) >= tissueLimit || !isMode(b)) continue;
    int end = b;
    while (end < vessel && fine[size_t(end)] >= kTissueEndFraction * fine[size_t(b)]) ++end;
    const double endValue = hist.binCenter(end);
    if (endValue >= t.vesselValue - 2.0 * t.noiseSigma) continue;  // runs into the vessels
    const double valley = *std::min_element(hs.begin() + end, hs.begin() + vessel + 1);
    if (valley >= kValleyFraction * hs[size_t(vessel)]) continue;   // no gap before the vessels
    // Partial-volume voxels of a two-class edge fill the range between background and lumen,
    // and on a regular grid their values repeat (a vessel along an axis shows the same
    // cross-section in every slice), so the smoothed histogram there is a row of bumps with
    // empty valleys: each passes the tests above. They are not a class: they lie against the
    // lumen, which the caller can check in the volume.
    if (partialVolume && (*partialVolume)(valueAt(refinedPeak(hs, b)) - 2.0 * t.noiseSigma, endValue,
                                          0.5 * (hist.binCenter(b) + t.vesselValue)))
      continue;
    t.tissueModeFound = true;
    t.tissueValue = valueAt(refinedPeak(hs, b));
    t.tissueEnd = endValue;
    guard = endValue + o.tissueSigmas * t.noiseSigma;
    break;
  }
  const double selection = t.backgroundValue + o.selectionFraction * (t.vesselValue - t.backgroundValue);
  t.lower = std::max({floorValue, selection, guard});
  if (t.lower >= t.vesselValue)
    return makeError(ErrorCode::InvalidArgument,
                     "automatic thresholds: the brightest mode " + num(t.vesselValue) + " does not clear the bone/tissue mode " +
                         num(t.tissueValue) + " (lower threshold would be " + num(t.lower) + "); give --lower and --upper");
  t.upper = 0.5 * (t.lower + t.vesselValue);
  return t;
}

namespace {

bool liesAgainstBrighter(const Volume& volume, double lo, double hi, double brighter, int threads) {
  // Every 7th voxel (deterministic; a prime stride does not alias with the grid's rows): those in
  // [lo, hi], and among them those with a voxel >= brighter within two voxels along an axis.
  const Dims3& d = volume.dims();
  const int64_t n = volume.voxelCount(), stride = 7;
  std::atomic<int64_t> inRange{0}, against{0};
  parallelChunks((n + stride - 1) / stride, 65536, resolveThreads(threads), [&](int64_t begin, int64_t end) {
    int64_t localIn = 0, localAgainst = 0;
    for (int64_t s = begin; s < end; ++s) {
      const int64_t idx = s * stride;
      const double v = volume.rescaleSlope() * volume.storedAt(idx) + volume.rescaleIntercept();
      if (v < lo || v > hi) continue;
      ++localIn;
      const int64_t i = idx % d.x, j = idx / d.x % d.y, k = idx / (d.x * d.y);
      bool near = false;
      for (int axis = 0; axis < 3 && !near; ++axis)
        for (int step : {-2, -1, 1, 2}) {
          const int64_t x = i + (axis == 0) * step, y = j + (axis == 1) * step, z = k + (axis == 2) * step;
          if (x < 0 || y < 0 || z < 0 || x >= d.x || y >= d.y || z >= d.z) continue;
          if (volume.valueAt(x, y, z) >= brighter) {
            near = true;
            break;
          }
        }
      localAgainst += near;
    }
    inRange += localIn;
    against += localAgainst;
  });
  // Counts are sums of integers: the same for any thread count.
  return inRange > 0 && double(against) >= kPartialVolumeFraction * double(inRange);
}

}  // namespace

Result<VesselThresholds> automaticThresholds(const Volume& volume, const ThresholdOptions& options) {
  AF_ASSIGN(const Histogram h, physicalHistogram(volume, options.bins, options.threads));
  const PartialVolumeTest test = [&](double lo, double hi, double brighter) {
    return liesAgainstBrighter(volume, lo, hi, brighter, options.threads);
  };
  return automaticThresholds(h, estimateNoiseSigma(volume), options, &test);
}

}  // namespace af::seg

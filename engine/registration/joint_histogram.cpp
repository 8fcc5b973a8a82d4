#include "registration/joint_histogram.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace af::registration {

const char* metricKindName(MetricKind kind) {
  return kind == MetricKind::MutualInformation ? "mi" : "nmi";
}

Result<MetricKind> metricKindFromName(const std::string& name) {
  if (name == "mi") return MetricKind::MutualInformation;
  if (name == "nmi") return MetricKind::NormalizedMutualInformation;
  return makeError(ErrorCode::InvalidArgument, "metric '" + name + "' is not one of mi, nmi");
}

Status validateHistogramSpec(const HistogramSpec& spec) {
  if (spec.bins < kMinBins || spec.bins > kMaxBins)
    return makeError(ErrorCode::InvalidArgument, "histogram bins " + std::to_string(spec.bins) + " outside [" +
                                                     std::to_string(kMinBins) + ", " + std::to_string(kMaxBins) + "]");
  const ValueRange* ranges[2] = {&spec.fixedRange, &spec.movingRange};
  const char* names[2] = {"fixed", "moving"};
  for (int i = 0; i < 2; ++i) {
    const ValueRange& r = *ranges[i];
    if (!std::isfinite(r.min) || !std::isfinite(r.max))
      return makeError(ErrorCode::NumericalFailure, std::string("the ") + names[i] + " volume's intensity range is not finite");
    if (!(r.max > r.min)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "the %s volume is constant (all voxels %g): mutual information is undefined",
                    names[i], r.min);
      return makeError(ErrorCode::NumericalFailure, buf);
    }
  }
  if (spec.weightOne == 0 || (spec.weightOne & (spec.weightOne - 1)) != 0 || spec.weightOne > kMaxWeightOne)
    return makeError(ErrorCode::InvalidArgument, "histogram weightOne must be a power of two <= 65536");
  if (!(spec.minOverlapFraction > 0.0 && spec.minOverlapFraction <= 1.0))
    return makeError(ErrorCode::InvalidArgument, "minimum overlap fraction must be in (0, 1]");
  return {};
}

uint32_t weightOneForSamples(int64_t samples) {
  if (samples <= 0) return kMaxWeightOne;
  uint32_t w = kMaxWeightOne;
  while (w > 0 && double(w) * double(samples) >= 281474976710656.0) w >>= 1;
  return w;
}

uint64_t JointHistogram::totalWeight() const {
  uint64_t sum = 0;
  for (uint64_t c : counts) sum += c;
  return sum;
}

namespace {
// -sum p log p over counts normalised by total (0 log 0 = 0).
double entropy(const std::vector<double>& counts, double total) {
  double h = 0.0;
  for (double c : counts)
    if (c > 0.0) {
      const double p = c / total;
      h -= p * std::log(p);
    }
  return h;
}
}  // namespace

Entropies entropiesOf(const JointHistogram& hist) {
  const int n = hist.bins;
  std::vector<double> fixedMarginal(size_t(n), 0.0), movingMarginal(size_t(n), 0.0), joint(hist.counts.size());
  double total = 0.0;
  for (int f = 0; f < n; ++f)
    for (int m = 0; m < n; ++m) {
      const double c = double(hist.counts[size_t(f * n + m)]);
      joint[size_t(f * n + m)] = c;
      fixedMarginal[size_t(f)] += c;
      movingMarginal[size_t(m)] += c;
      total += c;
    }
  Entropies e;
  if (total <= 0.0) return e;
  e.fixed = entropy(fixedMarginal, total);
  e.moving = entropy(movingMarginal, total);
  e.joint = entropy(joint, total);
  return e;
}

Result<MetricValue> metricFromHistogram(const JointHistogram& hist, MetricKind kind, double minOverlapFraction) {
  MetricValue v;
  v.samples = hist.samples;
  v.samplesInside = hist.inside();
  v.overlapFraction = hist.overlapFraction();
  if (hist.samples <= 0 || hist.counts.size() != size_t(hist.bins) * size_t(hist.bins))
    return makeError(ErrorCode::NumericalFailure, "empty joint histogram");
  if (v.overlapFraction < minOverlapFraction) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "insufficient overlap: %.2f%% of the fixed samples fall inside the moving volume (minimum %.1f%%)",
                  100.0 * v.overlapFraction, 100.0 * minOverlapFraction);
    return makeError(ErrorCode::NumericalFailure, buf);
  }
  if (hist.totalWeight() == 0) return makeError(ErrorCode::NumericalFailure, "joint histogram holds no weight");
  const Entropies e = entropiesOf(hist);
  if (kind == MetricKind::MutualInformation) {
    v.value = e.fixed + e.moving - e.joint;
  } else {
    if (!(e.joint > 0.0))
      return makeError(ErrorCode::NumericalFailure, "joint entropy is zero (both images constant over the overlap): NMI undefined");
    v.value = (e.fixed + e.moving) / e.joint;
  }
  if (!std::isfinite(v.value)) return makeError(ErrorCode::NumericalFailure, "metric is not finite");
  return v;
}

Result<MetricValue> metricOverAllSamples(const JointHistogram& hist, const std::vector<uint64_t>& fixedBinTotals,
                                           MetricKind kind, double minOverlapFraction) {
  AF_ASSIGN(MetricValue v, metricFromHistogram(hist, kind, minOverlapFraction));  // the checks and the overlap
  const int n = hist.bins;
  if (fixedBinTotals.size() != size_t(n))
    return makeError(ErrorCode::InvalidArgument, "fixed bin totals do not match the histogram's bins");
  std::vector<double> joint(size_t(n) * size_t(n), 0.0), fixedMarginal(size_t(n), 0.0), movingMarginal(size_t(n), 0.0);
  double total = 0.0;
  for (int f = 0; f < n; ++f) {
    double inside = 0.0;
    for (int m = 0; m < n; ++m) inside += double(hist.counts[size_t(f * n + m)]);
    // The samples of this fixed bin that fell outside, spread evenly: "moving value unknown".
    const double outside = std::max(0.0, double(fixedBinTotals[size_t(f)]) * double(hist.weightOne) - inside);
    for (int m = 0; m < n; ++m) {
      const double c = double(hist.counts[size_t(f * n + m)]) + outside / double(n);
      joint[size_t(f * n + m)] = c;
      movingMarginal[size_t(m)] += c;
    }
    fixedMarginal[size_t(f)] = inside + outside;
    total += inside + outside;
  }
  if (!(total > 0.0)) return makeError(ErrorCode::NumericalFailure, "joint histogram holds no weight");
  const double hf = entropy(fixedMarginal, total), hm = entropy(movingMarginal, total), hj = entropy(joint, total);
  if (kind == MetricKind::MutualInformation) {
    v.value = hf + hm - hj;
  } else {
    if (!(hj > 0.0)) return makeError(ErrorCode::NumericalFailure, "joint entropy is zero: NMI undefined");
    v.value = (hf + hm) / hj;
  }
  if (!std::isfinite(v.value)) return makeError(ErrorCode::NumericalFailure, "metric is not finite");
  return v;
}

}  // namespace af::registration

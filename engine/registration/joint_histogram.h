// Joint intensity histogram of a fixed and a (resampled) moving volume, and the information
// measures computed from it in double: mutual information (Maes et al. 1997,
// MI = H(F) + H(M) - H(F,M)) and normalised mutual information (Studholme et al. 1999,
// NMI = (H(F) + H(M)) / H(F,M)).
//
// Binning rule (shared by the GPU kernel and the CPU reference; both use the same code paths
// below or their GLSL transcription):
// - Ranges are fixed per volume ([min, max] of the full-resolution volume, computed once), so
//   a bin means the same intensities at every pyramid level and every transform.
// - Fixed intensities are binned hard: bin = floor((v - min) / (max - min) * bins), clamped. The
//   fixed volume is never resampled, so its bins are computed once per level on the CPU and the
//   GPU reads them: the two paths agree exactly on this axis.
// - Moving intensities are spread linearly over the two nearest bin centres
//   (t = (v - min) / (max - min) * (bins - 1); weights 1 - frac(t) and frac(t)), quantized to
//   integers summing to weightOne. A float/double difference of e in t changes the histogram
//   by about e * weightOne per sample (plus at most one unit of rounding), never by a whole
//   sample jumping a bin boundary, which is what keeps GPU and CPU metrics within 1e-5
//   relative. Only the inside/outside decision stays discrete; a sample flips it only when its
//   moving position is within ~1e-5 voxel of the moving grid's outer face.
// - Weights have 16 fractional bits (weightOne = 65536). The metric is a staircase in the
//   transform at the scale where one sample's weight changes by one unit; with 8 bits (256, the
//   kernel's limit before) those steps held the optimiser 0.01-0.03 mm away from a volume's
//   registration with itself, with 16 bits 0.0003-0.0005 mm (128^3 CT phantom, symmetric metric).
//   Totals are uint64 (the GPU sums 64-bit per workgroup), so no count can overflow.
#pragma once

#include <cstdint>
#include <vector>

#include "core/input_range.h"
#include "core/result.h"
#include "core/volume.h"

namespace af::registration {

enum class MetricKind { MutualInformation, NormalizedMutualInformation };
const char* metricKindName(MetricKind kind);  // "mi", "nmi"
Result<MetricKind> metricKindFromName(const std::string& name);

// Joint histogram bins per axis (docs/INPUT_RANGES.md; `register --bins`).
inline constexpr InputRange kHistogramBinsRange{4.0, 256.0, "",
                                                "fixed bins are stored as bytes; a GPU with 32 KiB of shared memory "
                                                "takes at most 64",
                                                true};
constexpr int kMinBins = int(kHistogramBinsRange.min);
constexpr int kMaxBins = int(kHistogramBinsRange.max);
constexpr uint32_t kMaxWeightOne = 65536;  // the kernel's per-flush sums are uint32 (shared/registration.h)

struct HistogramSpec {
  int bins = 64;
  ValueRange fixedRange;   // physical units
  ValueRange movingRange;
  uint32_t weightOne = 1;  // fixed-point weight of one sample
  // Evaluations whose share of lattice samples inside the moving grid falls below this fail
  // with NumericalFailure instead of returning a number (MI of a sliver is meaningless and
  // rewards moving the volumes apart).
  double minOverlapFraction = 0.1;
};

// Checks bins and ranges (a constant volume has no information: NumericalFailure).
Status validateHistogramSpec(const HistogramSpec& spec);
// Largest power of two <= kMaxWeightOne with weightOne * samples < 2^48 (uint64 totals with room
// to sum); 0 when even 1 fails.
uint32_t weightOneForSamples(int64_t samples);

inline int fixedBinOf(double value, const ValueRange& range, int bins) {
  const double t = (value - range.min) / (range.max - range.min) * double(bins);
  if (!(t > 0.0)) return 0;  // also maps NaN to 0; callers reject NaN volumes up front
  return t >= double(bins - 1) ? bins - 1 : int(t);
}

struct JointHistogram {
  int bins = 0;
  uint32_t weightOne = 1;
  int64_t samples = 0;         // lattice samples evaluated (inside + outside)
  int64_t outside = 0;         // samples outside the moving grid, excluded from counts
  std::vector<uint64_t> counts;  // [fixedBin * bins + movingBin], units of 1 / weightOne

  int64_t inside() const { return samples - outside; }
  double overlapFraction() const { return samples > 0 ? double(inside()) / double(samples) : 0.0; }
  uint64_t totalWeight() const;
};

struct Entropies {
  double fixed = 0.0, moving = 0.0, joint = 0.0;  // nats
};
Entropies entropiesOf(const JointHistogram& histogram);

struct MetricValue {
  double value = 0.0;          // MI (nats) or NMI (dimensionless, in [1, 2])
  double overlapFraction = 0.0;
  int64_t samplesInside = 0;
  int64_t samples = 0;
};

// The metric of a histogram, or NumericalFailure when the overlap is below the threshold,
// nothing was counted, or the joint entropy is zero (NMI undefined). Never NaN.
Result<MetricValue> metricFromHistogram(const JointHistogram& histogram, MetricKind kind,
                                        double minOverlapFraction);

// The same measures over every sampled point (issue 15: a metric that does not reward shrinking
// overlap). The plain estimate above counts only samples inside the moving grid, so a pose
// that pushes the hard-to-explain part of the fixed volume out of the moving field of view
// scores higher (tests/unit/registration/test_foreground_mask.cpp has a four-bin example where it
// does). Here the samples outside stay in the histogram with their fixed bins (fixedBinTotals[f]
// minus the inside weight of bin f: exact, since every inside sample contributes weightOne) and
// a moving value that is unknown: spread evenly over the moving bins. H(F) is then the same at
// every pose, and a region that leaves the overlap counts as if its moving values were noise, so
// hiding a region the images disagree on gains nothing. (A separate "outside" moving class
// would not do: the label itself tells the regions apart, and rewards the shrinking again.)
// The overlap threshold still applies.
Result<MetricValue> metricOverAllSamples(const JointHistogram& histogram, const std::vector<uint64_t>& fixedBinTotals,
                                           MetricKind kind, double minOverlapFraction);

}  // namespace af::registration

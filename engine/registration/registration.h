// Rigid 3-D/3-D registration by mutual information (seed 000, section 3.1): Powell + Brent
// over 6 rigid parameters (rigid_parameters.h), coarse to fine on a 2x pyramid of both volumes,
// each level's metric evaluated by the compute-shader joint histogram (or the fast CPU path
// when no Vulkan context is given). Result: movingFromFixed (fixed world -> moving world).
//
// Per level l (coarsest first): fixed and moving volumes averaged 2^l times; a jittered
// lattice of at most maxSamplesPerLevel fixed voxels (sample_lattice.h); the moving volume
// resampled trilinearly at them; Powell with steps and tolerances proportional to the level's
// fixed voxel size, so coarse levels move far and cheaply, and the finest level refines.
//
// Start: options.initialMovingFromFixed (identity or the user's rough alignment). With
// prealignment Auto, the start is compared on the coarsest level against the same transform
// translated so that the intensity centres of mass coincide; the better (higher metric,
// or the only one with enough overlap) is used. That recovers volumes whose world origins
// disagree by a lot. Centres of mass weight voxels by (value - min), so air counts as zero.
//
// Issue 15 (overlays you can trust) adds, in this order: foreground masks that decide where
// each grid is sampled (foreground_mask.h: automatic for volumes that are mostly one value, or
// given); the metric over every sample, those outside the moving grid counted with unknown moving values
// (joint_histogram.h, metricOverAllSamples), which does not reward shrinking overlap (used with
// masks, see sampleCounting); a coarse
// global search over the capture range on the coarsest level (global_search.h) whose best
// distinct poses each get the local optimiser there; and, at the end, the verdict with its
// confidence and evidence (verdict.h). A moving mask samples the moving grid, so it turns on the
// symmetric metric (the only half that samples there) when it is given, or when it is the only
// mask in effect.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/volume.h"
#include "registration/foreground_mask.h"
#include "registration/joint_histogram.h"
#include "registration/verdict.h"

namespace af::vk {
class Context;
}

namespace af::registration {

enum class PreAlignment { None, CentreOfMass, Auto };
Result<PreAlignment> preAlignmentFromName(const std::string& name);  // none, com, auto
const char* preAlignmentName(PreAlignment p);

struct RegistrationOptions {
  MetricKind metric = MetricKind::MutualInformation;
  int bins = 64;
  int levels = 0;                        // pyramid levels; 0: automaticLevelCount
  int64_t maxSamplesPerLevel = 1 << 18;  // fixed samples per evaluation (lattice stride chosen to fit)
  Mat4 initialMovingFromFixed = Mat4(1.0);
  PreAlignment preAlignment = PreAlignment::Auto;
  double minOverlapFraction = 0.1;
  int maxIterationsPerLevel = 12;        // Powell sweeps
  int maxEvaluationsPerLevel = 1500;
  // Final-level convergence: an iteration moving < toleranceMm (at the volume radius, and in
  // translation) and improving the metric by < relativeTolerance. Coarser levels scale
  // toleranceMm by their voxel size ratio.
  double toleranceMm = 0.05;
  double relativeTolerance = 1e-5;
  uint32_t samplingSeed = 1;             // jitter of the sample lattice
  // Inverse-consistent metric: the mean of the metric sampled on the fixed grid under T and on
  // the moving grid under T^-1 (each with the same binning: own values hard, resampled values
  // spread). The single-direction estimate treats the two volumes differently, which puts its
  // maximum a little off the truth (0.03-0.05 mm for a 9.6 mm-voxel volume against itself);
  // the symmetric mean S(T) = (A(T) + A'(T^-1)) / 2 has, for a volume against itself, a
  // stationary point at exactly the identity, and for any pair it does not depend on which
  // volume is called fixed. Costs two histograms per evaluation.
  bool symmetric = false;
  // After Powell on the finest level, Newton steps on a quadratic model fitted by central
  // differences over a stencil of polishStepVoxels fixed voxels (quadratic_polish.h): they look
  // past the small-scale roughness of the sampled metric on which line searches stop. 73 more
  // evaluations per step, two or three steps.
  bool polish = false;
  double polishStepVoxels = 0.025;
  int cpuThreads = 0;                    // CPU backend only; 0: all cores
  // Where the metric runs when a Vulkan context is given. Auto: on a CPU device (lavapipe) the
  // fast CPU path for every level, which is the same cores without the driver's dispatch, fence
  // and thread hand-offs (measured on this VM: as fast at 16.7 M samples, 2-3x faster on the
  // trust benchmark's levels of 18,000-262,000 samples; docs/BENCHMARKS.md, issue 15); on a GPU
  // the device for every level of at least 65,536 samples (level_metric.cpp). Device: the
  // device for those levels whatever its type (what the GPU registration tests use, so that the
  // kernel stays covered in the whole pipeline). Without a context the CPU path runs.
  enum class MetricBackend { Auto, Device };
  MetricBackend metricBackend = MetricBackend::Auto;
  // Sampling masks (0 = not sampled) on the fixed / moving grid, checked by maskForImage; null:
  // the automatic mask when automaticMasks is set (foreground_mask.h), else everywhere.
  const Volume* fixedMask = nullptr;
  const Volume* movingMask = nullptr;
  bool automaticMasks = true;
  // Which samples the metric counts (joint_histogram.h, metricOverAllSamples): Auto counts every
  // sample, those outside the moving grid with unknown values, when a sampling mask is in effect
  // (the masked, mostly empty volumes where a shrinking overlap paid), and only the inside ones
  // otherwise. Measured on the 96^3 CT phantom pair, counting all samples of an unmasked 3DRA whose
  // cube reaches beyond the CT's field of view at the truth (5 % of its samples) biased the
  // result: 0.31 against 0.08 mm (MI) and 0.65 against 0.14 mm (NMI).
  enum class SampleCounting { Auto, AllSamples, InsideOnly };
  SampleCounting sampleCounting = SampleCounting::Auto;
  bool globalSearch = true;
  double searchRotationDeg = 20.0;       // the capture range the search covers around the start
  double searchTranslationMm = 15.0;
  int localSearches = 3;                 // distinct grid poses the coarsest level optimises from (besides the start)
  double peakStepMm = 0.0;               // the verdict's perturbation; 0: max(2 mm, 2 finest voxels)
};

// The ranges of the options a user gives (docs/INPUT_RANGES.md; `register --levels`, `--samples`,
// `--search-deg`, `--search-mm`; the bins: kHistogramBinsRange), checked by the command line
// where it parses them and by validateRegistrationOptions.
inline constexpr InputRange kPyramidLevelsRange{0.0, 8.0, "",
                                                "0: automatic (coarsest grid >= 24 voxels); 8 halvings bring the "
                                                "largest grid, 65535 voxels an axis, below 256",
                                                true};
inline constexpr InputRange kSamplesPerLevelRange{4096.0, double(kMaxVolumeVoxels), "",
                                                  "fewer leave the joint histogram mostly noise; no level has more "
                                                  "voxels than the largest volume's 2^31",
                                                  true};
inline constexpr InputRange kSearchRotationDegRange{0.0, 90.0, "deg",
                                                    "0: no rotation search; beyond a quarter turn the start says "
                                                    "nothing about the pose"};
inline constexpr InputRange kSearchTranslationMmRange{0.0, 200.0, "mm",
                                                      "0: no translation search; 200 mm is the width of a head"};

// Refuses options outside those ranges (the messages name the command-line option, quote the value
// and give the range) and internal settings outside theirs.
Status validateRegistrationOptions(const RegistrationOptions& options);

struct RegistrationProgress {
  int level = 0;           // pyramid level being optimised (levelCount - 1 is the coarsest)
  int levelCount = 0;
  int evaluations = 0;     // total so far
  double value = 0.0;      // best metric so far at this level
  bool levelFinished = false;
  Mat4 movingFromFixed = Mat4(1.0);  // current best estimate
};
// Called after every metric evaluation and at the end of each level; returning false cancels
// (the registration returns ErrorCode::Cancelled).
using ProgressCallback = std::function<bool(const RegistrationProgress&)>;

struct LevelReport {
  int level = 0;
  Dims3 fixedDims, movingDims;
  double fixedSpacingMm = 0.0;  // smallest fixed voxel size at this level
  int64_t samples = 0;          // lattice samples per evaluation
  int strideVoxels = 1;
  int evaluations = 0;
  int iterations = 0;
  double value = 0.0;
  double overlapFraction = 0.0;
  bool converged = false;
  std::string stopReason;
  std::string polish;  // the finest level's quadratic polish: outcome, step, stencil (empty: not run)
  std::string backend;  // "gpu", or "cpu-fast" (levels of few samples run on the CPU, level_metric.cpp)
  double seconds = 0.0;
};

struct RegistrationResult {
  Mat4 movingFromFixed = Mat4(1.0);
  Mat4 startMovingFromFixed = Mat4(1.0);  // after prealignment
  std::string preAlignmentUsed;           // "initial" or "centre_of_mass"
  MetricKind metric = MetricKind::MutualInformation;
  double value = 0.0;                     // metric at the result on the finest level
  double overlapFraction = 0.0;
  // MI / min(H(fixed), H(moving)) at the result on the finest level; results below 0.02 are
  // refused (ErrorCode::NotConverged) as sharing no information.
  double sharedInformation = 0.0;
  int evaluations = 0;
  double seconds = 0.0;
  bool converged = false;  // the finest level met its tolerances (never true for a failed run)
  std::string backend;     // "gpu" when any level ran on the device, else "cpu" (LevelReport::backend per level)
  std::vector<LevelReport> levels;  // in the order run (coarsest first)
  std::string fixedMask, movingMask;      // "file", "automatic" or "none"
  double fixedMaskFraction = 1.0, movingMaskFraction = 1.0;  // of each grid sampled
  bool symmetricUsed = false;
  bool allSamplesUsed = false;            // the metric counted the samples outside the moving grid
  int searchPoses = 0;                    // grid poses scored by the global search (0: not run)
  VerdictEvidence evidence;
  RegistrationVerdict verdict;
};

// Checks both volumes can be registered: 3-D grids (>= 4 voxels per axis), finite invertible
// geometry, finite voxels, non-constant intensities. Messages name the volume (fixedName, movingName).
Status validateRegistrationInputs(const Volume& fixed, const Volume& moving, const std::string& fixedName = "fixed",
                                  const std::string& movingName = "moving");

// ctx == nullptr runs on the CPU (fast_cpu_metric.h, all cores): the fallback without a device.
// A result that is computed but not confirmed is still returned (ok), with verdict.confirmed
// false: callers decide how to refuse it (the command line exits 3).
Result<RegistrationResult> registerRigid(const Volume& fixed, const Volume& moving, const RegistrationOptions& options,
                                         const vk::Context* ctx, const ProgressCallback& progress = {});

// Intensity centre of mass in world mm, voxels weighted by (value - min).
Vec3 intensityCentreOfMass(const Volume& volume);

}  // namespace af::registration

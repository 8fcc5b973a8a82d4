// Which fixed voxels a metric evaluation samples, and the per-level data that the GPU kernel
// and the CPU reference share (the fixed bins of those voxels, the moving volume, the spec).
//
// A lattice takes one fixed voxel per cell of stride^3 voxels. With stride > 1 the voxel inside
// its cell is picked by an integer hash of the cell index (jittered stratified sampling): a
// regular sub-grid would alias with the moving grid and put ripples into the metric at
// whole-voxel shifts; the hash is the same in C++ and GLSL (shared/registration.h), so both
// paths sample exactly the same voxels. The sample set is fixed during an optimisation, so
// the metric is a deterministic function of the transform (needed by Brent's line searches).
//
// Each sample then sits at a sub-voxel offset from its voxel (a second hash, multiples of 1/1024
// voxel in (-1/2, 1/2) per axis, exact in float), and the fixed value there is interpolated
// too. On-grid samples make MI a biased function of sub-voxel shifts: at whole-voxel alignment
// the moving values are raw voxels, elsewhere trilinear averages of noisy neighbours, and that
// changing smoothing moved the self-registration optimum 0.02-0.05 mm off the identity (MI at
// the identity was a local minimum, measured on the 24^3 CT phantom). With both volumes sampled
// at the same random sub-voxel points that bias averages out; self-registration errors fell from
// 0.06-0.09 to 0.03-0.05 mm (what is left comes from the hard fixed / spread moving binning) and
// the seed pair's TRE from 0.063 / 0.109 mm (CT / MR) to 0.028 / 0.029 mm.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/volume.h"
#include "registration/joint_histogram.h"

namespace af::registration {

struct SampleLattice {
  Dims3 dims;              // lattice points per axis
  int strideVoxels = 1;
  uint32_t jitterSeed = 0;
  Dims3 fixedDims;         // grid the lattice lives on

  int64_t count() const { return dims.count(); }
  // Fixed voxel of lattice point (i, j, k); the same rule as the kernel.
  std::array<int64_t, 3> fixedVoxel(int64_t i, int64_t j, int64_t k) const;
  // Continuous fixed-voxel position of the sample: fixedVoxel plus its sub-voxel offset,
  // clamped to the grid's centres [0, dims - 1]; the same rule as the kernel.
  std::array<double, 3> fixedPoint(int64_t i, int64_t j, int64_t k) const;
};

// The smallest stride whose lattice has at most maxSamples points (maxSamples <= 0: stride 1).
SampleLattice makeSampleLattice(const Dims3& fixedDims, int64_t maxSamples, uint32_t jitterSeed);

// The fixed bin of a lattice point outside the fixed mask: every evaluator skips it (it counts
// neither inside nor outside the moving grid). Masked levels therefore allow at most 255 bins.
constexpr uint8_t kMaskedOutBin = 255;

// Everything one pyramid level's evaluations read. Shared (const) by the evaluators.
struct MetricLevel {
  Volume fixed;    // this level's fixed volume: its worldFromVoxel places the lattice
  Volume moving;   // this level's moving volume (resampled under the transform)
  SampleLattice lattice;
  HistogramSpec spec;
  std::vector<uint8_t> fixedBins;  // one per lattice point, x fastest (kMaskedOutBin: not sampled)
  int64_t sampleCount = 0;         // lattice points that are sampled (all of them without a mask)
  // Masked levels: the lattice index (x fastest) of each sampled point, ascending, so that the
  // evaluators walk only the sampled points. A mostly empty volume's lattice holds several times
  // more points than it samples (the masked stroke T2 of the trust benchmark: 830,584 points, 111,460
  // sampled), and walking the rest made the device kernel 2.5x slower than on the compact list
  // (docs/BENCHMARKS.md, issue 15). Empty without a mask (every point is sampled).
  std::vector<uint32_t> sampledPoints;
  // Sampled points per fixed bin: with the histogram's inside counts this gives how many samples
  // of each fixed bin fell outside the moving grid (metricOverAllSamples).
  std::vector<uint64_t> fixedBinTotals;
  bool masked = false;
};

// Builds a level: lattice, weightOne for its sample count, and the fixed bins. Fails when the
// spec is invalid (constant volume, bad bin count) or a volume holds NaN/inf voxels.
// fixedMask (optional, on the fixed grid, foreground_mask.h): only points whose nearest voxel
// is in the mask are sampled, and the stride is the smallest that keeps those within maxSamples
// (the lattice itself may then hold more points, which the evaluators skip cheaply).
Result<std::shared_ptr<const MetricLevel>> makeMetricLevel(Volume fixed, Volume moving, HistogramSpec spec,
                                                           int64_t maxSamples, uint32_t jitterSeed,
                                                           const Volume* fixedMask = nullptr);

// Texture coordinate mapping of the moving grid: (voxel + 0.5) / dims (the sampler's
// convention, so [0, 1] covers the grid's outer faces).
Mat4 movingTextureFromFixedVoxel(const MetricLevel& level, const Mat4& movingFromFixed);

}  // namespace af::registration

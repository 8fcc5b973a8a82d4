// Automatic hysteresis thresholds for contrast-filled vessels in a 3DRA volume, from the
// histogram of physical values.
//
// Method (a background model plus an upper mode, with a guard against bone):
//  1. Noise sigma from neighbouring-voxel differences (histogram.h); the histogram is smoothed
//     by that sigma, so a tissue class shows as one peak. Background: the dominant mode (air or
//     soft tissue fill most of a 3DRA); noise floor T0 = background + k_bg * sigma.
//  2. Vessels: the brightest significant mode above T0 (a maximum of the smoothed histogram over
//     +-2 sigma whose window holds at least max(30, 2e-5 N) voxels). In 3DRA, iodinated
//     contrast is the brightest material; a sparse bright tail is not a mode. At low resolution
//     the lumen mode of the large vessels is small but still the brightest peak.
//  3. Bone guard: scanning down from the vessel mode, the first significant mode below
//     `tissueContrastFraction` of the vessel contrast whose distribution ends (smoothed count
//     below 20% of its peak: 1.8 sigma above a Gaussian mode, 0.84 sigma above the top of a
//     plateau such as cortical bone) before the vessel mode, with a valley below half the vessel peak in between, is a
//     tissue class (skull). Hysteresis from vessels that pierce the skull floods it when the
//     supra-threshold noise voxels of bone percolate (26-connected site percolation needs ~10%
//     of them), so the lower threshold clears that end by k_tissue = 1 sigma (mode + 2.9 sigma
//     for a Gaussian bone mode, plateau top + 1.9 sigma: 0.2-3% of bone voxels above it). A mode whose tail runs into the vessels without a valley (partial
//     volume of small vessels, diluted contrast) is not a separate class, and neither is a mode
//     most of whose voxels lie within two voxels (along an axis) of a voxel brighter than
//     half-way from it to the vessel mode (issue 14): on a clean two-class volume the partial-volume
//     edge voxels repeat slice after slice along an axis-aligned vessel and make isolated
//     histogram bumps, which once raised the lower threshold to ~70 % of the contrast.
//  4. lower = max(T0, background + selectionFraction (vessel mode - background), bone guard),
//     by default half-way: the half-way value is where a partial-volume voxel is half vessel, so the segmentation (and the mesh at
//     this iso-value) follows the true vessel wall. upper = half-way between lower and the
//     vessel mode: voxels closer to full contrast than to the wall are sure vessel seeds.
// Errors: empty or constant volume, no significant mode above the background (no vessels),
// a vessel mode that does not clear the bone guard.
#pragma once

#include <functional>

#include "core/volume.h"
#include "segmentation/histogram.h"

namespace af::seg {

struct ThresholdOptions {
  double backgroundSigmas = 5.0;         // k_bg
  double tissueSigmas = 1.0;             // k_tissue, beyond the end of the bone mode
  double tissueContrastFraction = 0.7;   // modes below this fraction of the vessel contrast are tissue
  // lower = max(T0, background + selectionFraction * contrast, bone guard). 0.5 (the wall) for
  // the segmentation; the vessel analysis selects from 0.3 so that vessels blurred below half
  // contrast still get a centreline (their wall is still at the half-maximum, half_maximum.h).
  double selectionFraction = 0.5;
  int bins = 1024;
  int threads = 0;
};

struct VesselThresholds {
  double lower = 0.0, upper = 0.0;       // physical units
  double noiseSigma = 0.0;               // as used (at least half a bin)
  double backgroundValue = 0.0;
  double vesselValue = 0.0;              // the contrast mode
  bool tissueModeFound = false;
  double tissueValue = 0.0, tissueEnd = 0.0;  // the bone guard's mode and its upper end, when found
};

// Whether the voxels valued in [lo, hi] are mostly the partial-volume edge of voxels valued at
// least `brighter` (they lie against them). The volume overload answers it from the volume.
using PartialVolumeTest = std::function<bool(double lo, double hi, double brighter)>;

Result<VesselThresholds> automaticThresholds(const Histogram& histogram, double noiseSigma,
                                            const ThresholdOptions& options = {},
                                            const PartialVolumeTest* partialVolume = nullptr);
Result<VesselThresholds> automaticThresholds(const Volume& volume, const ThresholdOptions& options = {});

// Both finite and lower <= upper; the message names both values.
Status validateThresholds(double lower, double upper);

}  // namespace af::seg

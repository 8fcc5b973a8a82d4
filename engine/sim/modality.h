// How each phantom kind images the shared anatomy: a value per tissue class, the stored voxel
// type and rescale, the default noise and the default grid (dimensions and field of view).
// Values are in the physical unit of the kind: 3DRA reconstruction units (uint16, contrast
// filled vessels far above bone), CT Hounsfield units, MR T1-weighted arbitrary units.
#pragma once

#include <array>
#include <string>

#include "core/input_range.h"
#include "core/result.h"
#include "core/volume.h"
#include "sim/tissue.h"

namespace af::sim {

enum class PhantomKind { Angio, Ct, Mr };

const char* phantomKindName(PhantomKind kind);  // "angio", "ct", "mr"
Result<PhantomKind> phantomKindFromName(const std::string& name);

struct ModalityContrast {
  std::array<double, kTissueCount> valueByTissue{};  // physical value, indexed by Tissue
  VoxelType voxelType = VoxelType::UInt16;
  double rescaleSlope = 1.0, rescaleIntercept = 0.0;  // physical = slope * stored + intercept
  double defaultNoiseSigma = 0.0;  // in physical units
  bool ricianNoise = false;        // magnitude MR: |signal + n1 + i n2|, else additive Gaussian

  double value(Tissue t) const { return valueByTissue[size_t(t)]; }
};

const ModalityContrast& modalityContrast(PhantomKind kind);

// The seed's grids (section 5 of the fusion paper: a 256^3 3DRA and a 256 x 256 x 198 CT).
// The field of view is fixed per kind; a smaller `size` only coarsens the spacing, so every size
// shows the same anatomy.
//   angio: 256^3, 204.8 mm cube, 0.8 mm isotropic
//   ct:    256 x 256 x 198, 230.4 x 230.4 x 198 mm, 0.9 x 0.9 x 1.0 mm
//   mr:    256 x 256 x 198, 240 x 240 x 198 mm, 0.9375 x 0.9375 x 1.0 mm
struct PhantomGrid {
  Dims3 dims;
  Vec3 spacingMm{0.0};
  Vec3 fieldOfViewMm{0.0};  // dims * spacing: the extent of the voxel faces
};

// The largest grid dimension a user asks for (docs/INPUT_RANGES.md; `phantom --size`).
inline constexpr InputRange kPhantomSizeRange{16.0, 1024.0, "voxels",
                                              "below 16 no vessel is resolved; a 1024^3 grid is 2 GiB of uint16",
                                              true};
constexpr int kMinPhantomSize = int(kPhantomSizeRange.min);
constexpr int kMaxPhantomSize = int(kPhantomSizeRange.max);
constexpr int kSeedPhantomSize = 256;

// `size` is the largest dimension (0 = the seed's 256). The z count of ct/mr scales with it
// (198 / 256 * size, rounded, at least 1).
Result<PhantomGrid> phantomGrid(PhantomKind kind, int size);

}  // namespace af::sim

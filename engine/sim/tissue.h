// Tissue classes of the shared analytic head anatomy, and the vessel-mask labels. One anatomy
// is imaged by all three phantom kinds, so a tissue class is the ground truth that links a 3DRA
// voxel, a CT voxel and an MR voxel showing the same point.
#pragma once

#include <cstdint>

namespace af::sim {

enum class Tissue : uint8_t {
  Air = 0,
  SoftTissue,    // scalp and neck (skin, fat, muscle)
  CorticalBone,  // outer and inner skull tables
  Diploe,        // cancellous bone between the tables
  Csf,           // subarachnoid space between the inner table and the brain
  GreyMatter,    // cortical shell of the brain
  WhiteMatter,
  Ventricle,     // lateral ventricles (CSF)
  Tumour,        // enhancing lesion
  Artery,        // vessel tree: trunk, branches, AVM feeder
  Vein,          // AVM draining vein
  Aneurysm,      // saccular aneurysm on the trunk
  Nidus,         // AVM nidus vessels
};
constexpr int kTissueCount = 13;

const char* tissueName(Tissue tissue);
inline bool isVesselTissue(Tissue t) { return t >= Tissue::Artery; }

// Values of the uint8 ground-truth vessel mask (Phantom::vesselMask). Non-zero = vessel.
enum class VesselLabel : uint8_t { None = 0, Artery = 1, Vein = 2, Aneurysm = 3, Nidus = 4 };

Tissue tissueFromVesselLabel(VesselLabel label);
VesselLabel vesselLabelFromTissue(Tissue tissue);  // None for non-vessel tissues

}  // namespace af::sim

// The shared analytic anatomy (head + vessels) in the fixed world, and the two ways to read it:
// the hard tissue label at a point (ground truth for tests and target registration errors) and
// the partial-volume value a modality shows for a voxel centred there.
#pragma once

#include <cstdint>

#include "sim/head_anatomy.h"
#include "sim/modality.h"
#include "sim/vessel_field.h"
#include "sim/vessel_tree.h"

namespace af::sim {

struct Anatomy {
  uint64_t anatomySeed = 1;
  HeadGeometry head;      // constant: headGeometry()
  VesselTree vessels;     // drawn from anatomySeed
  VesselField labelField; // margin 0: exact inside tests only
};

Anatomy buildAnatomy(uint64_t anatomySeed);

// Tissue at a fixed-world point: the vessel it lies in (deepest piece) if any, else the head
// tissue. Vessels run through every head tissue they cross (the trunk pierces neck and skull).
Tissue tissueAt(const Anatomy& anatomy, const Vec3& fixedMm);

struct AnatomySample {
  double value;        // physical value in the modality's unit, before bias field and noise
  Tissue tissue;       // hard label at the point (as tissueAt)
};

// Paints the solids in order (head outer to inner, vessels last), each covering what is below it
// by its coverage of a voxel of width footprintMm. footprint 0 gives the hard value of `tissue`.
// `field` must have been built with marginMm >= footprintMm.
AnatomySample sampleAnatomy(const Anatomy& anatomy, const VesselField& field,
                            const ModalityContrast& contrast, const Vec3& fixedMm, double footprintMm);

}  // namespace af::sim

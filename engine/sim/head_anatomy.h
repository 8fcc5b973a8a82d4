// The head of the shared anatomy, defined once in the fixed (3DRA) world, RAS mm, centred on
// the world origin (the C-arm isocentre): nested ellipsoids for scalp, skull tables, diploe, CSF,
// grey and white matter, two lateral ventricles, a spherical tumour and a neck below.
//
// Each layer is an ellipsoid whose semi-axes are the outer ones minus the cumulative thickness,
// so the layers are strictly nested and a thickness is exact on the three axes (and slightly
// thinner elsewhere). The head does not depend on any seed.
#pragma once

#include <limits>

#include "sim/shapes.h"
#include "sim/tissue.h"

namespace af::sim {

struct HeadGeometry {
  NeckCylinder neck;        // soft tissue below the head
  Ellipsoid scalp;          // outer skin surface: semi-axes 74 (LR) x 92 (AP) x 84 (SI) mm
  Ellipsoid skullOuter;     // scalp 5 mm
  Ellipsoid diploe;         // outer table 1.8 mm
  Ellipsoid innerTable;     // diploe 3.0 mm
  Ellipsoid intracranial;   // inner table 1.7 mm (skull 6.5 mm in total)
  Ellipsoid greyMatter;     // subarachnoid CSF 2.0 mm
  Ellipsoid whiteMatter;    // cortex 3.5 mm
  Ellipsoid ventricleLeft;  // lateral ventricles, inside the white matter
  Ellipsoid ventricleRight;
  Ellipsoid tumour;         // sphere of radius 12 mm in the left frontal lobe, inside the brain
};

// The one head every phantom shows (a constant).
const HeadGeometry& headGeometry();

// Calls paint(tissue, signedDistanceMm) for the head's solids in painting order (outer to inner;
// a later solid covers an earlier one). A solid is skipped (not painted) when the solid that
// contains it is farther than skipMarginMm outside p: then it cannot cover p either. Callers
// pass at least the voxel footprint so that soft edges are never cut off.
template <typename Paint>
void forEachHeadSolid(const HeadGeometry& h, const Vec3& pMm, double skipMarginMm, Paint&& paint) {
  paint(Tissue::SoftTissue, signedDistance(h.neck, pMm));
  const Ellipsoid* chain[] = {&h.scalp,        &h.skullOuter, &h.diploe,     &h.innerTable,
                              &h.intracranial, &h.greyMatter, &h.whiteMatter};
  constexpr Tissue chainTissue[] = {Tissue::SoftTissue, Tissue::CorticalBone, Tissue::Diploe,
                                    Tissue::CorticalBone, Tissue::Csf, Tissue::GreyMatter,
                                    Tissue::WhiteMatter};
  int reached = 0;  // number of chain solids within the margin
  for (; reached < 7; ++reached) {
    const double d = signedDistance(*chain[reached], pMm);
    if (d > skipMarginMm) break;
    paint(chainTissue[reached], d);
  }
  if (reached == 7) {
    paint(Tissue::Ventricle, signedDistance(h.ventricleLeft, pMm));
    paint(Tissue::Ventricle, signedDistance(h.ventricleRight, pMm));
  }
  if (reached >= 6) paint(Tissue::Tumour, signedDistance(h.tumour, pMm));
}

// Tissue of the head (vessels not included) whose surface contains p: the last painted solid
// with a negative distance, Air outside everything.
Tissue headTissueAt(const HeadGeometry& head, const Vec3& pMm);

}  // namespace af::sim

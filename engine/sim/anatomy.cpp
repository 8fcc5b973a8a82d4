#include "sim/anatomy.h"

namespace af::sim {

Anatomy buildAnatomy(uint64_t anatomySeed) {
  Anatomy a;
  a.anatomySeed = anatomySeed;
  a.head = headGeometry();
  a.vessels = generateVesselTree(a.head, anatomySeed);
  a.labelField = VesselField(a.vessels, 0.0);
  return a;
}

Tissue tissueAt(const Anatomy& anatomy, const Vec3& fixedMm) {
  const VesselHit hit = anatomy.labelField.nearest(fixedMm);
  if (hit.distanceMm < 0.0) return tissueFromVesselLabel(hit.label);
  return headTissueAt(anatomy.head, fixedMm);
}

AnatomySample sampleAnatomy(const Anatomy& anatomy, const VesselField& field,
                            const ModalityContrast& contrast, const Vec3& p, double footprintMm) {
  AnatomySample s{contrast.value(Tissue::Air), Tissue::Air};
  forEachHeadSolid(anatomy.head, p, footprintMm, [&](Tissue tissue, double d) {
    const double cover = coverage(d, footprintMm);
    if (cover > 0.0) s.value += cover * (contrast.value(tissue) - s.value);
    if (d < 0.0) s.tissue = tissue;
  });
  const VesselHit hit = field.nearest(p);
  if (hit.label != VesselLabel::None) {
    const Tissue vessel = tissueFromVesselLabel(hit.label);
    const double cover = coverage(hit.distanceMm, footprintMm);
    if (cover > 0.0) s.value += cover * (contrast.value(vessel) - s.value);
    if (hit.distanceMm < 0.0) s.tissue = vessel;
  }
  return s;
}

}  // namespace af::sim

#include "sim/head_anatomy.h"

namespace af::sim {

namespace {

Ellipsoid shrunk(const Ellipsoid& e, double thicknessMm) {
  return {e.centerMm, e.semiAxesMm - Vec3(thicknessMm)};
}

HeadGeometry makeHead() {
  HeadGeometry h;
  // A neck narrower than the head at z = -40 so that it joins the scalp below the skull base.
  h.neck = NeckCylinder{Vec2(0.0, -5.0), Vec2(50.0, 55.0), -40.0};
  h.scalp = Ellipsoid{Vec3(0.0), Vec3(74.0, 92.0, 84.0)};
  h.skullOuter = shrunk(h.scalp, 5.0);
  h.diploe = shrunk(h.skullOuter, 1.8);
  h.innerTable = shrunk(h.diploe, 3.0);
  h.intracranial = shrunk(h.innerTable, 1.7);
  h.greyMatter = shrunk(h.intracranial, 2.0);
  h.whiteMatter = shrunk(h.greyMatter, 3.5);
  // Lateral ventricles: elongated anterior-posterior, either side of the midline, slightly
  // superior of the centre (white matter semi-axes are 57 x 75 x 67 mm, so they stay inside).
  h.ventricleLeft = Ellipsoid{Vec3(-9.0, 2.0, 12.0), Vec3(5.0, 22.0, 9.0)};
  h.ventricleRight = Ellipsoid{Vec3(9.0, 2.0, 12.0), Vec3(5.0, 22.0, 9.0)};
  // Left (x < 0), anterior (y > 0), superior (z > 0); 12 mm radius keeps it inside the grey
  // matter surface and clear of the ventricles by more than 10 mm.
  h.tumour = Ellipsoid{Vec3(-28.0, 25.0, 28.0), Vec3(12.0)};
  return h;
}

}  // namespace

const HeadGeometry& headGeometry() {
  static const HeadGeometry head = makeHead();
  return head;
}

Tissue headTissueAt(const HeadGeometry& head, const Vec3& pMm) {
  Tissue t = Tissue::Air;
  forEachHeadSolid(head, pMm, 0.0, [&](Tissue tissue, double d) {
    if (d < 0.0) t = tissue;
  });
  return t;
}

}  // namespace af::sim

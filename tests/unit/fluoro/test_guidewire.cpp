// Guidewire geometry: the vessel route, arc-length tip positions, the exact chord of a mitred
// cylinder piece, and the projected wire's integrated optical depth (a conservation check of
// the pixel-aperture sampling and the mitre tiling).
#include <catch2/catch.hpp>

#include <cmath>

#include "fluoro/guidewire_path.h"
#include "fluoro/guidewire_projection.h"
#include "sim/anatomy.h"

using namespace af;
using namespace af::fluoro;

namespace {

const sim::VesselTree& tree() {
  static const sim::VesselTree t = sim::buildAnatomy(1).vessels;
  return t;
}

// Distance from a point to the nearest centreline point of any artery segment.
double distanceToArteries(const Vec3& p) {
  double best = 1e9;
  for (const auto& s : tree().segments)
    if (s.kind == sim::VesselKind::Artery)
      for (const Vec3& q : s.pointsMm) best = std::min(best, glm::length(p - q));
  return best;
}

}  // namespace

TEST_CASE("the AVM route runs from the trunk root along arteries to the nidus entry", "[fluoro][guidewire]") {
  const GuidewirePath path = guidewirePathTo(tree(), VesselTarget::AvmFeeder).value();
  const auto& feeder = tree().segments[size_t(tree().nidus.feederSegment)];
  CHECK(path.pointsMm.front() == tree().segments[0].pointsMm.front());
  CHECK(path.pointsMm.back() == feeder.pointsMm.back());
  CHECK(path.lengthMm() > 50.0);
  for (size_t i = 1; i < path.pointsMm.size(); ++i) {
    // Continuous: no jump larger than the centreline step (a bad join would jump to a branch).
    REQUIRE(glm::length(path.pointsMm[i] - path.pointsMm[i - 1]) <= sim::kCentrelineStepMm + 1e-6);
    REQUIRE(path.arcLengthMm[i] > path.arcLengthMm[i - 1]);
    REQUIRE(distanceToArteries(path.pointsMm[i]) < 1e-9);
  }
}

TEST_CASE("the aneurysm route leaves the trunk at the neck and ends in the sac", "[fluoro][guidewire]") {
  const GuidewirePath path = guidewirePathTo(tree(), VesselTarget::Aneurysm).value();
  const auto& a = tree().aneurysm;
  CHECK(glm::length(path.pointsMm.back() - a.centerMm) < 1e-9);
  const Vec3 neck = tree().segments[size_t(a.segment)].pointsMm[size_t(a.pointIndex)];
  CHECK(path.pointsMm[path.pointsMm.size() - 2] == neck);
  CHECK(vesselTargetFromName("aneurysm").value() == VesselTarget::Aneurysm);
  CHECK_FALSE(vesselTargetFromName("heart").ok());
  CHECK_FALSE(guidewirePathToSegmentEnd(tree(), 100000).ok());
}

TEST_CASE("inserted length maps to a tip on the path and a wire of that length", "[fluoro][guidewire]") {
  const GuidewirePath path = guidewirePathTo(tree(), VesselTarget::AvmFeeder).value();
  for (double s : {0.3, 10.0, 37.77, path.lengthMm() - 0.01, path.lengthMm() + 50.0}) {
    const auto wire = path.inserted(s);
    REQUIRE(wire.size() >= 2);
    double length = 0.0;
    for (size_t i = 1; i < wire.size(); ++i) length += glm::length(wire[i] - wire[i - 1]);
    CHECK(length == Approx(std::min(s, path.lengthMm())).epsilon(1e-9));
    CHECK(glm::length(wire.back() - path.pointAt(s)) < 1e-12);
  }
  CHECK(path.inserted(0.0).empty());
  CHECK_FALSE(makeGuidewirePath({Vec3(0.0), Vec3(0.0)}).ok());
}

TEST_CASE("chord through a cylinder piece matches the closed form", "[fluoro][guidewire]") {
  const double r = 0.5;
  const Vec3 a(-5, 0, 0), b(5, 0, 0), n(1, 0, 0);
  // Perpendicular ray at offset d from the axis: 2 sqrt(r^2 - d^2).
  for (double d : {0.0, 0.2, 0.45}) {
    const double chord = chordThroughPiece({0, -100, d}, {0, 1, 0}, a, b, r, n, n);
    CHECK(chord == Approx(2.0 * std::sqrt(r * r - d * d)).epsilon(1e-9));  // roots 100 mm out
  }
  CHECK(chordThroughPiece({0, -100, 0.6}, {0, 1, 0}, a, b, r, n, n) == 0.0);
  // Oblique at angle theta to the axis: 2 r / sin(theta).
  const double theta = 0.7;
  const Vec3 dir(std::cos(theta), std::sin(theta), 0.0);
  CHECK(chordThroughPiece(-100.0 * dir, dir, a, b, r, n, n) == Approx(2.0 * r / std::sin(theta)).epsilon(1e-12));
  // Outside the end planes: nothing; a collinear chain of pieces adds up to one cylinder.
  CHECK(chordThroughPiece({6, -100, 0}, {0, 1, 0}, a, b, r, n, n) == 0.0);
  const Vec3 shallow = glm::normalize(Vec3(1.0, 0.15, 0.02));
  const Vec3 origin = Vec3(-3.0, 0, 0) - 20.0 * shallow;
  double sum = 0.0;
  for (int k = 0; k < 10; ++k) sum += chordThroughPiece(origin, shallow, {-5.0 + k, 0, 0}, {-4.0 + k, 0, 0}, r, n, n);
  CHECK(sum == Approx(chordThroughPiece(origin, shallow, a, b, r, n, n)).epsilon(1e-12));
}

TEST_CASE("projected wire depth integrates to mu x volume x magnification^2", "[fluoro][guidewire]") {
  // A bent wire (quarter circle, radius 20 mm, 0.6 mm pieces) near the isocenter: the detector
  // integral of the optical depth, sum(depth) * pitch^2, equals mu * pi r^2 L * M^2 for a thin
  // object at magnification M (to first order in its depth extent / SOD).
  geometry::CarmPose pose;
  pose.detectorWidthPx = pose.detectorHeightPx = 256;
  pose.pixelPitchMm = {0.4, 0.4};
  const geometry::CarmGeometry g = geometry::computeCarmGeometry(pose).value();
  std::vector<Vec3> arc;
  const int pieces = 52;  // 0.6 mm each
  for (int k = 0; k <= pieces; ++k) {
    const double phi = 0.5 * kPi * k / pieces;
    arc.push_back(Vec3(20.0 * std::cos(phi) - 10.0, 0.0, 20.0 * std::sin(phi) - 10.0));
  }
  GuidewireSpec spec;
  spec.diameterMm = 0.6;
  spec.muPerMm = 2.0;
  spec.tipLengthMm = 0.0;
  Image depth(256, 256);
  REQUIRE(addGuidewireDepth(g, arc, spec, depth).ok());
  double sum = 0.0, peak = 0.0;
  for (float v : depth.pixels) sum += v, peak = std::max(peak, double(v));
  const double lengthMm = 20.0 * 0.5 * kPi * (2.0 * std::sin(0.25 * kPi / pieces)) / (0.5 * kPi / pieces);
  const double expected = 2.0 * kPi * 0.09 * lengthMm * g.magnificationAtIsocenter * g.magnificationAtIsocenter;
  CHECK(sum * 0.16 == Approx(expected).epsilon(0.01));
  // The tip coil is more opaque than the shaft.
  spec.tipLengthMm = 10.0;
  spec.tipMuPerMm = 8.0;
  Image withTip(256, 256);
  REQUIRE(addGuidewireDepth(g, arc, spec, withTip).ok());
  const geometry::ProjectedPoint tip = project(g, arc.back()), base = project(g, arc.front());
  CHECK(withTip.at(int(std::lround(tip.pixel.x)), int(std::lround(tip.pixel.y)) + 1) >
        2.0f * withTip.at(int(std::lround(base.pixel.x)) - 1, int(std::lround(base.pixel.y))));
  CHECK(peak > 0.5 * 2.0 * 0.6);  // a 0.6 mm wire on 0.27 mm iso pixels keeps most of its peak
  CHECK_FALSE(addGuidewireDepth(g, arc, spec, depth, 0).ok());
  Image wrongSize(10, 10);
  CHECK_FALSE(addGuidewireDepth(g, arc, spec, wrongSize).ok());
}

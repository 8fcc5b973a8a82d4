// The verdict's rules (verdict.h) and the global search's grid and selection (global_search.h).
#include <catch2/catch.hpp>

#include "registration/global_search.h"
#include "registration/verdict.h"

using namespace af;
using namespace af::registration;

namespace {
VerdictEvidence good() {
  VerdictEvidence e;
  e.converged = true;
  e.peakDrop = 0.1;
  e.peakStepMm = 2.0;
  e.runnerUpGap = 0.5;
  e.runnerUpDistanceMm = 20.0;
  e.localSearches = 4;
  e.overlapFraction = 1.0;
  e.sharedInformation = 0.3;
  return e;
}
}  // namespace

TEST_CASE("A result with strong evidence is confirmed with confidence 1", "[registration][verdict]") {
  const RegistrationVerdict v = judgeRegistration(good());
  CHECK(v.confirmed);
  CHECK(v.reason == "confirmed");
  CHECK(v.confidence == Approx(1.0));
}

TEST_CASE("Each weak piece of evidence refuses the result with its own reason and lowers the confidence",
          "[registration][verdict]") {
  struct Case { const char* reason; void (*spoil)(VerdictEvidence&); };
  const Case cases[] = {
      {"not_converged", [](VerdictEvidence& e) { e.converged = false; }},
      {"weak_information", [](VerdictEvidence& e) { e.sharedInformation = 0.05; }},
      {"low_overlap", [](VerdictEvidence& e) { e.overlapFraction = 0.2; }},
      {"ambiguous", [](VerdictEvidence& e) { e.runnerUpGap = 0.004; }},
      {"weak_optimum", [](VerdictEvidence& e) { e.peakDrop = 0.001; }},
      {"weak_optimum", [](VerdictEvidence& e) { e.peakDrop = -0.02; }},  // a neighbour scores higher
      {"beyond_search_range", [](VerdictEvidence& e) { e.beyondSearch = true; }},
  };
  for (const Case& c : cases) {
    VerdictEvidence e = good();
    c.spoil(e);
    const RegistrationVerdict v = judgeRegistration(e);
    CAPTURE(c.reason, v.detail);
    CHECK_FALSE(v.confirmed);
    CHECK(v.reason == c.reason);
    CHECK(v.confidence >= 0.0);
    CHECK(v.confidence <= 0.5);
    CHECK_FALSE(v.detail.empty());
  }
}

TEST_CASE("The search grid covers the capture range around its centre, the centre first", "[registration][search]") {
  RigidParametrization param;
  param.centerMm = Vec3(10.0, -5.0, 30.0);
  param.radiusMm = 60.0;
  const Mat4 centre = rigidFromRotationVector(Vec3(0.1, 0.0, -0.05), Vec3(3.0, 4.0, -2.0));
  const std::vector<Mat4> grid = searchGrid(centre, param, 20.0, 15.0);
  REQUIRE(grid.size() == 27 * 7);
  CHECK(poseDistanceMm(grid[0], centre, {Vec3(0.0), Vec3(50.0, 0.0, 0.0)}) < 1e-9);
  double maxAngle = 0.0, maxShift = 0.0;
  for (const Mat4& pose : grid) {
    const Mat4 update = glm::inverse(centre) * pose;
    maxAngle = std::max(maxAngle, rotationAngleDeg(update));
    maxShift = std::max(maxShift, glm::length(transformPoint(update, param.centerMm) - param.centerMm));
    CHECK_FALSE(beyondSearchRegion(pose, centre, param.centerMm, 20.0, 15.0));
  }
  CHECK(maxAngle == Approx(std::sqrt(3.0) * 12.0).epsilon(0.02));  // corners of the +-0.6 x 20 deg cube
  CHECK(maxShift == Approx(9.0).epsilon(1e-9));
  const Mat4 far = centre * glm::translate(Mat4(1.0), Vec3(0.0, 45.0, 0.0));
  CHECK(beyondSearchRegion(far, centre, param.centerMm, 20.0, 15.0));
}

TEST_CASE("bestDistinct keeps the best valid poses at least the given distance apart", "[registration][search]") {
  const std::vector<Vec3> points{Vec3(0.0), Vec3(10.0, 0.0, 0.0), Vec3(0.0, 10.0, 0.0)};
  auto at = [](double x) { return glm::translate(Mat4(1.0), Vec3(x, 0.0, 0.0)); };
  const std::vector<SearchPose> poses{{at(0.0), 0.5, true}, {at(1.0), 0.9, true}, {at(2.0), 0.8, true},
                                      {at(20.0), 0.7, true}, {at(40.0), 5.0, false}};
  const std::vector<SearchPose> best = bestDistinct(poses, 3, 5.0, points);
  REQUIRE(best.size() == 2);  // 0.9 at 1 mm, then 0.7 at 20 mm; 0.8 and 0.5 are within 5 mm of the first
  CHECK(best[0].value == 0.9);
  CHECK(best[1].value == 0.7);
}

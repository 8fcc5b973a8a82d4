// The patient-motion check (motion/motion_check.h) on frames of the fluoroscopy simulator
// (guidewire, quantum noise) of the CT head phantom moved by known rigid motions: the check's
// similarity against the double CPU reference DRR, detection of motion and of stillness, the
// single- and two-view corrections against the truth, the analytic derivatives against DRR
// differences, and refusal of frames that do not fit.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/perspective_projection.h"
#include "fluoro/fluoro_simulator.h"
#include "gpu/gpu_fixture.h"
#include "apps/session/motion_schedule.h"
#include "motion/motion_check.h"
#include "render/drr_geometry.h"
#include "sim/phantom.h"

using namespace af;

namespace {

struct Scene {
  sim::Phantom ct;
  fluoro::GuidewirePath path;
  Vec3 centre;
};

const Scene& scene() {
  static const Scene s = [] {
    sim::PhantomOptions po;
    po.kind = sim::PhantomKind::Ct;
    po.size = 96;
    Scene out{sim::generatePhantom(po).value(), {}, {}};
    out.path = fluoro::transformPath(fluoro::guidewirePathTo(out.ct.anatomy.vessels, fluoro::VesselTarget::AvmFeeder).value(),
                                     out.ct.movingFromFixed);
    Vec3 lo, hi;
    out.ct.volume.worldBounds(lo, hi);
    out.centre = 0.5 * (lo + hi);
    return out;
  }();
  return s;
}

geometry::CarmPose pose(double primaryDeg, double secondaryDeg = 0.0) {
  geometry::CarmPose p;
  p.primaryDeg = primaryDeg;
  p.secondaryDeg = secondaryDeg;
  p.detectorWidthPx = p.detectorHeightPx = 256;
  p.pixelPitchMm = Vec2(1.2);
  return p;
}

Mat4 motionAbout(const Vec3& centre, const Vec3& rotationDeg, const Vec3& translationMm) {
  return glm::translate(Mat4(1.0), centre + translationMm) * rigidFromRotationVector(glm::radians(rotationDeg), Vec3(0.0)) *
         glm::translate(Mat4(1.0), -centre);
}

motion::MotionView frameOf(const geometry::CarmPose& p, const Mat4& patientMotion, uint64_t seed) {
  const fluoro::MovedPatient moved = fluoro::movePatient(scene().ct.volume, scene().path, patientMotion);
  fluoro::FluoroSimulatorOptions o;
  o.frameCount = 1;
  o.seed = seed;
  o.wireStartMm = 0.6 * scene().path.lengthMm();
  auto sim = fluoro::FluoroSimulator::create(test::gpu(), moved.volume, moved.path, fluoro::fixedPose(p), std::nullopt, o);
  REQUIRE(sim.ok());
  auto f = (*sim)->simulate(0);
  REQUIRE(f.ok());
  return {p, std::nullopt, f->frame.image};
}

std::unique_ptr<motion::MotionChecker> checker() {
  auto c = motion::MotionChecker::create(test::gpu(), scene().ct.volume, {});
  REQUIRE(c.ok());
  return std::move(c).value();
}

}  // namespace

TEST_CASE("motion check: the similarity is the gradient correlation with the double reference DRR") {
  AF_REQUIRE_GPU();
  const auto c = checker();
  const motion::MotionView view = frameOf(pose(20.0), Mat4(1.0), 3);
  const auto gpuSimilarity = c->similarityAt({view}, Mat4(1.0), 128);
  REQUIRE(gpuSimilarity.ok());
  // The same analysis with the CPU reference line integrals (double, 0.25 mm steps).
  const motion::AnalysedView a = motion::analyseView(view, 128, 1.0).value();
  PerspectiveProjection projection = render::perspectiveFromCarm(a.geometry, 0.25);
  Image depth = referenceLineIntegrals(scene().ct.volume, projection, AttenuationMap::fromHounsfield());
  for (float& v : depth.pixels) v = -v;
  const double reference = motion::gradientCorrelation(a.frame, motion::centralGradients(motion::gaussianSmooth(depth, 1.0)), a.mask);
  INFO("GPU " << (*gpuSimilarity)[0] << ", reference " << reference);
  CHECK((*gpuSimilarity)[0] == Approx(reference).margin(2e-3));
  CHECK(reference > 0.95);  // the frame is the volume's own projection (plus wire and noise)
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("motion check: still frames pass, moved frames are caught, with the shift they cause") {
  AF_REQUIRE_GPU();
  const auto c = checker();
  const geometry::CarmGeometry g = geometry::computeCarmGeometry(pose(0.0)).value();
  for (uint64_t seed : {1u, 2u, 3u}) {
    const auto r = c->check({frameOf(pose(0.0), Mat4(1.0), seed)});
    REQUIRE(r.ok());
    INFO("still frame, seed " << seed << ": displacement " << r->displacementMm << " mm, similarity " << r->similarity);
    CHECK(r->conclusive);
    CHECK_FALSE(r->moved);
    CHECK(r->verdict == "still");
    CHECK(r->displacementMm < 0.3);
    CHECK(r->drrs == 3);
  }
  struct Case {
    Vec3 rotationDeg, translationMm;
  };
  for (const Case& m : {Case{{0, 0, 0}, {1.5, 0, 0}}, Case{{0, 0, 0}, {0, 0, -1.2}}, Case{{0, 1.5, 0}, {0, 0, 0}},
                        Case{{2.0, 0, 0}, {0, 0, 0}}, Case{{0.5, -0.5, 0.8}, {0.8, 0.5, -0.6}}}) {
    const Mat4 truth = motionAbout(scene().centre, m.rotationDeg, m.translationMm);
    const double shift = c->projectionErrorMm(g, truth, Mat4(1.0));
    const auto r = c->check({frameOf(pose(0.0), truth, 5)});
    REQUIRE(r.ok());
    INFO("rotation " << m.rotationDeg.x << " " << m.rotationDeg.y << " " << m.rotationDeg.z << " deg, translation "
                     << m.translationMm.x << " " << m.translationMm.y << " " << m.translationMm.z << " mm: true shift "
                     << shift << " mm, detected " << r->displacementMm << " mm");
    CHECK(r->moved);
    CHECK(r->verdict == "moved");
    CHECK(r->displacementMm == Approx(shift).epsilon(0.35));
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("motion check: a translation along the central ray is invisible in its view and seen by a second") {
  AF_REQUIRE_GPU();
  const auto c = checker();
  // 3 mm towards the detector of the frontal view (+y): its overlay hardly shifts.
  const Mat4 truth = motionAbout(scene().centre, {0, 0, 0}, {0, 3.0, 0});
  const geometry::CarmGeometry frontal = geometry::computeCarmGeometry(pose(0.0)).value();
  CHECK(c->projectionErrorMm(frontal, truth, Mat4(1.0)) < 0.25);
  const motion::MotionView ap = frameOf(pose(0.0), truth, 7), lateral = frameOf(pose(90.0), truth, 8);
  const auto one = c->check({ap});
  const auto two = c->check({ap, lateral});
  REQUIRE(one.ok());
  REQUIRE(two.ok());
  CHECK_FALSE(one->moved);
  CHECK(two->moved);
  CHECK(two->views[1].displacementMm == Approx(3.0).epsilon(0.35));
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("motion check: the estimated correction undoes the motion, on one view and on two") {
  AF_REQUIRE_GPU();
  const auto c = checker();
  const Mat4 truth = motionAbout(scene().centre, {1.5, -2.0, 2.5}, {3.0, -2.0, 1.5});
  const motion::MotionView ap = frameOf(pose(0.0), truth, 11), oblique = frameOf(pose(70.0, 20.0), truth, 12);
  const geometry::CarmGeometry g = geometry::computeCarmGeometry(pose(0.0)).value();
  const double before = c->projectionErrorMm(g, truth, Mat4(1.0));

  const auto one = c->estimate({ap}, {});
  REQUIRE(one.ok());
  const double oneError = c->projectionErrorMm(g, truth, one->patientMotion);
  INFO("one view: projection error " << before << " -> " << oneError << " mm, " << one->verdict << ", "
                                      << one->iterations << " iterations");
  CHECK(oneError < 0.5);
  CHECK(one->similarityAfter[0] > one->similarityBefore[0]);
  // movingFromFixed is the inverse of the detected motion (the T.json convention).
  CHECK(motion::translationMm(one->movingFromFixed * one->patientMotion) < 1e-9);

  const auto two = c->estimate({ap, oblique}, {});
  REQUIRE(two.ok());
  const double twoError3d = c->targetErrorMm(truth, two->patientMotion);
  INFO("two views: 3-D error " << c->targetErrorMm(truth, Mat4(1.0)) << " -> " << twoError3d << " mm, " << two->verdict);
  CHECK(twoError3d < 1.0);
  CHECK(c->projectionErrorMm(g, truth, two->patientMotion) < 0.5);
  CHECK(two->verdict == "confirmed");
  CHECK(two->confidence > 0.5);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("motion check: the image-plane derivatives agree with DRR differences") {
  AF_REQUIRE_GPU();
  const motion::MotionView view = frameOf(pose(30.0), Mat4(1.0), 2);
  const motion::AnalysedView a = motion::analyseView(view, 128, 1.0).value();
  const motion::DrrModel model = motion::DrrModel::create(test::gpu(), scene().ct.volume, 2.0, AttenuationMap::fromHounsfield()).value();
  const auto analytic = model.linearize(a, Mat4(1.0), 1.0, true);
  const auto drr = model.linearize(a, Mat4(1.0), 1.0, false);
  REQUIRE(analytic.ok());
  REQUIRE(drr.ok());
  // Rotation about the central ray (exact in the image plane) and the two in-plane translations
  // (first order in the depth spread) correlate closely; the translation along the ray (a
  // magnification change of about 0.1 % per mm) only roughly.
  for (int k = 2; k < 6; ++k) {
    const double gc = motion::gradientCorrelation(analytic->columns[size_t(k)], drr->columns[size_t(k)]);
    INFO("parameter " << k << ": gradient correlation " << gc);
    CHECK(gc > (k == 5 ? 0.5 : 0.9));
  }
  CHECK(model.drrCount() == 3 + 7);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("motion check: frames that do not fit are refused or called inconclusive") {
  AF_REQUIRE_GPU();
  const auto c = checker();
  motion::MotionView view = frameOf(pose(0.0), Mat4(1.0), 4);
  motion::MotionView wrongSize = view;
  wrongSize.pose.detectorWidthPx = 300;
  auto r = c->check({wrongSize});
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("300") != std::string::npos);
  CHECK_FALSE(c->check({}).ok());
  CHECK_FALSE(c->check({view, view, view}).ok());
  motion::MotionView colour = view;
  colour.frame = Image(256, 256, 3);
  CHECK_FALSE(c->check({colour}).ok());
  // A frame of another projection (the lateral view given with the frontal pose): inconclusive.
  motion::MotionView other = frameOf(pose(90.0), Mat4(1.0), 4);
  other.pose = pose(0.0);
  const auto wrong = c->check({other});
  REQUIRE(wrong.ok());
  INFO(wrong->verdict << ", similarity " << wrong->similarity);
  CHECK_FALSE(wrong->conclusive);
  CHECK(wrong->moved);  // nothing shows that the overlay still fits
  CHECK(wrong->verdict.rfind("inconclusive", 0) == 0);
  // A blank frame (every pixel at the window's clamp): no pixels to compare.
  motion::MotionView blank = view;
  std::fill(blank.frame.pixels.begin(), blank.frame.pixels.end(), 1.0f);
  const auto none = c->check({blank});
  REQUIRE(none.ok());
  CHECK_FALSE(none->conclusive);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("motion check: a stepped check does one DRR per step and ends where check() does") {
  AF_REQUIRE_GPU();
  const auto c = checker();
  const Mat4 truth = motionAbout(scene().centre, {0.0, 0.0, 1.0}, {1.0, 0.0, 0.5});
  const std::vector<motion::MotionView> views{frameOf(pose(0.0), truth, 21), frameOf(pose(90.0), truth, 22)};
  auto job = c->startCheck(views);
  REQUIRE(job.ok());
  CHECK(job->stepsLeft() == 2 * 3 + 1);  // three DRRs a view, then the solve
  int steps = 0;
  while (!job->done()) {
    const int left = job->stepsLeft();
    REQUIRE(job->step().ok());
    CHECK(job->stepsLeft() == left - 1);
    ++steps;
  }
  CHECK(steps == 7);
  CHECK(job->step().ok());  // a finished job stays finished
  const auto direct = c->check(views);
  REQUIRE(direct.ok());
  CHECK(job->result().moved == direct->moved);
  CHECK(job->result().drrs == direct->drrs);
  CHECK(job->result().displacementMm == Approx(direct->displacementMm).margin(1e-9));
  CHECK(job->result().similarity == Approx(direct->similarity).margin(1e-12));
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("motion check on a schedule: due every period, stepped only where the frame period has room") {
  AF_REQUIRE_GPU();
  auto schedule = app::MotionSchedule::create(test::gpu(), scene().ct.volume, 1.0, {});
  REQUIRE(schedule.ok());
  app::MotionSchedule& s = **schedule;
  const motion::MotionView still = frameOf(pose(0.0), Mat4(1.0), 31);
  CHECK_FALSE(s.verdict().known);
  REQUIRE(s.offer(still.frame, still.pose, 0.0).ok());
  CHECK(s.checksStarted() == 1);
  // No room, no work: a budget below one step's expected cost runs nothing.
  CHECK(s.runIdle(0.0).value() == 0.0);
  CHECK(s.runIdle(0.5 * s.stepEstimateMs()).value() == 0.0);
  // A frame later the check is still running: no second one starts.
  REQUIRE(s.offer(still.frame, still.pose, 1.0 / 30.0).ok());
  CHECK(s.checksStarted() == 1);
  int frames = 1;
  while (!s.verdict().known && frames < 100) {
    REQUIRE(s.runIdle(40.0).ok());
    REQUIRE(s.offer(still.frame, still.pose, frames / 30.0).ok());
    ++frames;
  }
  INFO("frames until the verdict: " << frames << ", step estimate " << s.stepEstimateMs() << " ms");
  REQUIRE(s.verdict().known);
  CHECK(s.verdict().text == "still");
  CHECK_FALSE(s.verdict().moved);
  CHECK(s.checksFinished() == 1);
  CHECK(s.checkLatencyS().back() > 0.0);
  // The next check starts one period after the first frame it checked.
  REQUIRE(s.offer(still.frame, still.pose, 0.99).ok());
  CHECK(s.checksStarted() == 1);
  const motion::MotionView moved = frameOf(pose(0.0), motionAbout(scene().centre, {0, 0, 0}, {2.0, 0, 0}), 32);
  REQUIRE(s.offer(moved.frame, moved.pose, 1.0).ok());
  CHECK(s.checksStarted() == 2);
  REQUIRE(s.runIdle(1e9).ok());
  CHECK(s.verdict().moved);
  CHECK(s.verdict().atSeconds == 1.0);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("motion check: a correction beyond the verified range is reported but not confirmed") {
  AF_REQUIRE_GPU();
  const auto c = checker();
  const Mat4 truth = motionAbout(scene().centre, {0, 0, 0}, {7.0, 0, 3.0});
  const auto e = c->estimate({frameOf(pose(0.0), truth, 41)}, {});
  REQUIRE(e.ok());
  INFO(e->verdict << ", " << motion::translationMm(e->patientMotion) << " mm");
  CHECK(motion::translationMm(e->patientMotion) > 5.0);
  CHECK(e->verdict.rfind("beyond the verified range", 0) == 0);
  CHECK(e->confidence <= 0.5);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

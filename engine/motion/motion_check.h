// The check that the patient has not moved since the 3-D data were registered to the C-arm
// (machine-based registration holds only while the patient lies still): each fluoroscopy frame
// is compared, through its C-arm pose, with the DRR of the registered volume.
//
// check(): one linearised 2-D/3-D alignment step at the check resolution (128 px by default,
// 3 DRRs per view: motion_view.h) gives the motion that best explains the frame; the patient has
// moved when that motion displaces the volume's projection, averaged over points spread through
// it (registration/target_error.h), by movedThresholdMm or more at the isocentre plane of some
// view. This is the overlay error the clinician would see; a motion that one view cannot see (a
// translation along its central ray) does not shift that view's overlay, and a second view at
// another angle makes it visible. The similarity reported is the gradient correlation of frame
// and DRR at the registered pose (image_gradients.h).
//
// estimate(): the rigid correction by Gauss-Newton iterations over a resolution pyramid, on one
// view or two.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/input_range.h"
#include "motion/motion_solver.h"
#include "motion/motion_view.h"

namespace af::motion {

struct MotionCheckOptions {
  int checkSizePx = 128;           // longer side of the analysed image, at most
  double smoothingPx = 1.0;        // Gaussian sigma at the analysed size
  double drrStepMm = 2.0;
  double movedThresholdMm = 0.5;   // mean projection displacement at the isocentre plane
  double minSimilarity = 0.5;      // below this at the registered pose: inconclusive (moved: true)
  AttenuationMap attenuation = AttenuationMap::fromHounsfield();
};
// Valid ranges (docs/INPUT_RANGES.md), checked by validateMotionCheckOptions and by the
// `motion-check` options.
inline constexpr InputRange kCheckSizePxRange{16.0, 1024.0, "px",
                                              "below 16 px no vessel edge survives; above 1024 the check is no longer fast",
                                              true};
inline constexpr InputRange kMovedThresholdMmRange{1e-3, 50.0, "mm", "a shift at the isocentre; 50 mm is a lost registration"};
inline constexpr InputRange kMotionDrrStepMmRange{0.1, 10.0, "mm", "the check's DRR is coarse: finer steps only cost time"};
Status validateMotionCheckOptions(const MotionCheckOptions& options);

struct ViewCheck {
  double similarity = 0.0;        // gradient correlation at the registered pose
  double displacementMm = 0.0;    // of the detected motion's projection, isocentre plane
  double contrast = 0.0;          // frame gradient per model gradient
};

struct MotionCheckResult {
  bool conclusive = true;
  bool moved = false;
  std::string verdict;            // "still", "moved", or "inconclusive: <reason>"
  double similarity = 0.0;        // the lowest of the views'
  double displacementMm = 0.0;    // the largest of the views'
  std::vector<ViewCheck> views;
  Mat4 patientMotion{1.0};        // the detected motion (first order)
  int drrs = 0;
  double milliseconds = 0.0;       // busy time (the steps of a job, not the gaps between them)
};

struct MotionEstimateOptions {
  std::vector<int> levelSizesPx{64, 128, 256};  // coarse to fine
  int maxIterationsPerLevel = 4;
  int maxIterationsFinest = 3;             // the finest level costs 4x the one before
  double toleranceMm = 0.1;  // a step moving the projection this little at the isocentre ends a level
  double costTolerance = 1e-3;             // so does a relative gain in the robust cost this small
  // All six derivatives from DRRs (7 a step); with analyticInPlane four come from the image-
  // plane motion field (motion_view.h, 3 DRRs a step), whose depth approximation biases the
  // weakly seen out-of-plane rotations (a 2 degree axial turn was driven the wrong way).
  bool analyticInPlane = false;
  double captureMm = 25.0, captureDeg = 15.0;
  // Corrections larger than this are reported but not confirmed: beyond it the benchmark found
  // wrong local optima that look as good as the truth (docs/BENCHMARKS.md, issue 15 part 2).
  double verifiedMm = 5.0, verifiedDeg = 5.0;
  double minSimilarity = 0.5;              // after the correction, for "confirmed"
  // Start from the in-plane translation an image-shift search finds on the coarsest level
  // (shift_search.h), up to captureMm.
  bool shiftSearch = true;
};

struct MotionEstimate {
  Mat4 patientMotion{1.0};
  Mat4 movingFromFixed{1.0};      // the correction, T.json convention (rigid_motion.h)
  std::string verdict;            // "confirmed" or the reason it is not
  double confidence = 0.0;        // 0 to 1
  std::vector<double> similarityBefore, similarityAfter;  // per view, at the finest level
  MotionParameters standardError{};
  std::vector<std::string> weakDirections;  // world axes the views hardly constrain
  int iterations = 0, drrs = 0;
  bool converged = false;
  double startShiftMm = 0.0;      // the shift search's translation (0: it found none better)
  double milliseconds = 0.0;
};

class MotionChecker;

// The volume the check compares frames with, placed in the C-arm's world: a volume registered
// to that world by movingFromFixed (T.json convention: fixed = the C-arm's, moving = the
// volume's own) gets worldFromVoxel = movingFromFixed^-1 * worldFromVoxel. Identity for a 3DRA.
// Takes the volume by value: move it in to place it without a copy.
Volume inCarmWorld(Volume volume, const Mat4& movingFromFixed);

// A check spread over several calls, one DRR per step(), so that a session can run it in the
// time left between live frames without delaying any (MotionChecker::check runs one to the end).
class MotionCheckJob {
 public:
  bool done() const { return done_; }
  // Renders the next DRR or, once all are there, solves and fills result().
  Status step();
  const MotionCheckResult& result() const { return result_; }  // once done()
  int stepsLeft() const;

 private:
  friend class MotionChecker;
  MotionCheckJob() = default;
  Status finish();

  const MotionChecker* checker_ = nullptr;
  std::vector<AnalysedView> analysed_;
  std::vector<std::vector<Mat4>> motions_;   // per view: the DRRs its linearisation needs
  std::vector<std::vector<Image>> images_;
  size_t view_ = 0;
  bool done_ = false;
  int drrsAtStart_ = 0;
  MotionCheckResult result_;
};

class MotionChecker {
 public:
  static Result<std::unique_ptr<MotionChecker>> create(const vk::Context& ctx, const Volume& volume,
                                                       const MotionCheckOptions& options);
  Result<MotionCheckResult> check(const std::vector<MotionView>& views) const;
  // The same check, to be stepped; the views are analysed (reduced) here.
  Result<MotionCheckJob> startCheck(const std::vector<MotionView>& views) const;
  Result<MotionEstimate> estimate(const std::vector<MotionView>& views, const MotionEstimateOptions& options) const;

  // Gradient correlation of each view's frame with the DRR of the volume moved by patientMotion,
  // at the analysed size sizePx.
  Result<std::vector<double>> similarityAt(const std::vector<MotionView>& views, const Mat4& patientMotion,
                                           int sizePx) const;
  // Mean distance at the isocentre plane between the projections of the points moved by a and
  // by b (the projection error of a correction when one of them is the truth).
  double projectionErrorMm(const geometry::CarmGeometry& geometry, const Mat4& a, const Mat4& b) const;
  // Mean 3-D distance between the points moved by a and by b.
  double targetErrorMm(const Mat4& a, const Mat4& b) const;
  const std::vector<Vec3>& targetPoints() const { return points_; }

 private:
  friend class MotionCheckJob;
  MotionChecker() = default;
  Result<std::vector<AnalysedView>> analyse(const std::vector<MotionView>& views, int sizePx) const;

  std::unique_ptr<DrrModel> model_;
  MotionCheckOptions options_;
  std::vector<Vec3> points_;
  Vec3 centreMm_{0.0};
};

}  // namespace af::motion

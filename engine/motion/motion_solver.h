// One Gauss-Newton step of the motion check's 2-D/3-D alignment, in the gradient domain:
// over every unmasked pixel and both gradient components of every view v,
//     frameGradient = beta_v * (modelGradient + sum_k column_k . (A_v * dp))
// where beta_v is the view's unknown contrast (the frame is a windowed log image, linear in the
// DRR's optical depth up to that scale and an offset that the gradient removes), A_v maps the
// world motion parameters to the view's (rigid_motion.h), and dp is the world update. Solved by
// iteratively reweighted least squares with Huber weights (the guidewire, devices and contrast
// that the DRR does not hold are outliers), with a small Tikhonov term on the total motion (prior + dp,
// prior = the motion so far): a direction the views hardly constrain (along one view's central
// ray; an out-of-plane rotation traded against an in-plane shift) stays near no motion instead
// of drifting along the valley from step to step, while well-seen directions are barely
// affected (the weight is 1e-3 of the best-seen direction's curvature).
#pragma once

#include <vector>

#include "core/result.h"
#include "motion/motion_view.h"

namespace af::motion {

struct StackedView {
  const LinearizedView* linearized = nullptr;
  ParameterMap viewFromWorld{};
};

struct MotionStep {
  MotionParameters update{};         // dp, world parameters (deg, mm)
  MotionParameters standardError{};  // of dp, pixels taken as independent (a lower bound)
  std::vector<double> contrast;      // beta per view
  double residualScale = 0.0;        // robust sigma of the gradient residuals
  int pixels = 0;                    // rows used / 2
};

// Fails (NumericalFailure) when a view's model and frame gradients are not positively related
// (nothing to align) or there are too few unmasked pixels.
// The robust cost the step minimises, at models without their derivatives: per view the
// contrast refitted by weighted least squares, the Huber loss of the residuals at the given
// robust sigma (a step's residualScale), summed over the views. Lower is better; comparing it
// before and after a step keeps the iterations on one objective.
double alignmentCost(const std::vector<const AnalysedView*>& views, const std::vector<Gradients>& models,
                     double residualScale);

Result<MotionStep> solveMotionStep(const std::vector<StackedView>& views, const MotionParameters& prior = {});

}  // namespace af::motion

// The coarse start of the motion correction: the patient's translation across each view's
// central ray, from an exhaustive search of image shifts (the gradient correlation of the frame
// with the DRR shifted by whole pixels, refined by a parabola through the neighbours) on the
// coarsest analysed views. A large in-plane shift is what takes a Gauss-Newton start outside its
// capture range (a few pixels of the smoothed image); this puts the start inside it. The views'
// shifts become one world translation by least squares, with a small ridge so that a single
// view's unseen direction (its central ray) stays at zero.
#pragma once

#include <vector>

#include "motion/motion_view.h"

namespace af::motion {

struct ShiftSearch {
  Vec3 translationMm{0.0};
  std::vector<Vec2> shiftPx;                      // per view, frame relative to the model
  std::vector<double> similarityAtZero, similarityAtShift;
};

// models[v] are the gradients of the model of views[v] at the current motion; shifts up to
// radiusPx in each direction.
ShiftSearch searchTranslation(const std::vector<AnalysedView>& views, const std::vector<Gradients>& models, int radiusPx);

// Gradient correlation of the frame with the model displaced by (dx, dy) whole pixels, over the
// unmasked pixels where both overlap.
double shiftedGradientCorrelation(const AnalysedView& view, const Gradients& model, int dx, int dy);

}  // namespace af::motion

// A Newton step on a quadratic model of the cost fitted by central differences over a stencil
// of half-width h around the optimiser's result (the last step of the finest level).
//
// Why: MI estimated from a finite sample is rough at small scales (each sample's moving value
// has kinks where it crosses a bin centre or a voxel face, and weights are fixed-point), so a
// derivative-free line search stops on whichever small bump is nearest, 0.0003-0.0013 mm from
// the smooth optimum on a 64^3 volume against itself. Differences over h >> the bumps' scale
// see the smooth part: gradient g_i = (f(+h e_i) - f(-h e_i)) / 2h, Hessian from the second
// differences and the four-point cross terms, step = -H^-1 g. 1 + 2n + 2n(n - 1) evaluations
// (73 for the six rigid parameters).
//
// The step is applied only when the model is trusted: every stencil cost finite and below
// `rejectAbove` (no lost overlap), H positive definite (a minimum, not a saddle), and the step
// inside the stencil (|step|_inf <= h). Otherwise x0 is kept and `reason` says why.
#pragma once

#include <string>
#include <vector>

#include "registration/powell.h"

namespace af::registration {

struct QuadraticPolishResult {
  std::vector<double> x;     // x0 + step, or x0 when the step was refused
  bool applied = false;
  double stepLength = 0.0;   // |step|_2 of the computed step (also when refused)
  int evaluations = 0;
  std::string reason;        // "applied", "not a minimum", "step leaves the stencil", "cost failed"
};

// cost errors (cancellation, device loss) are returned as is.
Result<QuadraticPolishResult> polishQuadratic(const CostFunction& cost, const std::vector<double>& x0, double h,
                                              double rejectAbove);

}  // namespace af::registration

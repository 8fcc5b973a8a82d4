// Powell's direction-set method (Powell 1964; the update rule of Numerical Recipes' powell)
// with Brent line searches (Brent 1973), derivative-free as the seed's registration uses it.
// Parameters are expected in comparable units (here mm, see rigid_parameters.h): directions
// are kept at unit length so that steps and tolerances are lengths in parameter space.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/result.h"

namespace af::registration {

struct PowellOptions {
  int maxIterations = 20;        // direction-set sweeps
  int maxEvaluations = 2000;
  double initialStep = 2.0;      // first bracketing step along a direction
  double maxStep = 120.0;        // bracketing never looks further than this
  double lineTolerance = 0.05;   // absolute tolerance of each line minimum
  // Converged when one sweep both moves the point by at most parameterTolerance (largest
  // coordinate change) and lowers the cost by at most relativeTolerance * |cost|.
  double parameterTolerance = 0.1;
  double relativeTolerance = 1e-5;
};

struct PowellResult {
  std::vector<double> x;
  double cost = 0.0;
  int iterations = 0;
  int evaluations = 0;
  bool converged = false;
  std::string stopReason;  // "converged", "max_iterations", "max_evaluations"
};

// An error from the cost function (cancellation, device loss) aborts the minimisation and is
// returned as is; costs must be finite.
using CostFunction = std::function<Result<double>(const std::vector<double>&)>;

Result<PowellResult> minimizePowell(const CostFunction& cost, std::vector<double> x0, const PowellOptions& options);

}  // namespace af::registration

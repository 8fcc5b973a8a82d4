// Taubin lambda/mu smoothing (G. Taubin, "A signal processing approach to fair surface design",
// SIGGRAPH 1995): a shrinking Laplacian step (lambda > 0) followed by an inflating one
// (mu < -lambda) per iteration, a low-pass filter that removes the marching-cubes staircase
// without the volume loss of plain Laplacian smoothing, so thin vessels keep their calibre.
// Topology is untouched; normals are recomputed from the smoothed surface. Jacobi updates over
// vertex ranges: the same result for any thread count.
#pragma once

#include "core/mesh.h"

namespace af::seg {

struct TaubinOptions {
  int iterations = 10;   // lambda + mu pairs
  double lambda = 0.5;
  double mu = -0.53;     // pass-band k_PB = 1/lambda + 1/mu ~ 0.11
  int threads = 0;
};

// Errors: negative iterations, lambda not in (0, 1), mu not in (-1, -lambda).
Status taubinSmooth(Mesh& mesh, const TaubinOptions& options);

}  // namespace af::seg

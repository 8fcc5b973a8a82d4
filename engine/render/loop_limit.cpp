#include "render/loop_limit.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace af::render {

double gridDiagonalMm(const Dims3& dims, const Mat3& worldFromVoxel) {
  double diagonalMm = 0.0;
  for (double sy : {-1.0, 1.0})
    for (double sz : {-1.0, 1.0})
      diagonalMm = std::max(diagonalMm, glm::length(worldFromVoxel * Vec3(double(dims.x), sy * double(dims.y), sz * double(dims.z))));
  return diagonalMm;
}

double raySamples(double chordMm, double stepMm) { return std::floor(chordMm / stepMm) + 1.0; }

double smallestStepMm(double chordMm, double maxSamples) {
  return std::ceil(1e4 * chordMm / std::max(maxSamples - 1.0, 1.0)) / 1e4;
}

Status checkRayLoopLimit(const vk::Context& ctx, const std::string& what, double chordMm, double stepMm) {
  const int limit = ctx.shaderLoopLimit();
  if (limit <= 0) return {};
  const double samples = raySamples(chordMm, stepMm);
  if (samples < limit) return {};
  std::ostringstream msg;
  msg << what << ": at a step of " << stepMm << " mm a ray through this volume (" << std::lround(chordMm)
      << " mm at most) takes up to " << std::llround(samples) << " samples, and this device ends a shader's loops after "
      << limit << " iterations (lavapipe): use a step of at least " << smallestStepMm(chordMm, limit - 1) << " mm";
  return makeError(ErrorCode::InvalidArgument, msg.str());
}

}  // namespace af::render

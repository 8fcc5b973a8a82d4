// Ray marchers against the device's limit on a shader's loop iterations
// (vk::Context::shaderLoopLimit): llvmpipe ends every loop of an invocation, all together, after
// 65535 iterations without an error, so a ray of more samples would be composited short. The
// DRR and projection kernels check before the dispatch (one loop pass a sample); the volume ray
// caster flags a cut ray itself (raycast.comp) and names the step that fits from here.
#pragma once

#include <string>

#include "core/math.h"
#include "core/result.h"
#include "core/volume.h"
#include "vk/context.h"

namespace af::render {

// The longest chord through a grid of dims voxels: its longest corner-to-corner diagonal, mm.
double gridDiagonalMm(const Dims3& dims, const Mat3& worldFromVoxel);

// The samples a ray of chordMm takes at stepMm on a lattice (at most floor(chord / step) + 1),
// and the smallest step (rounded up to 0.1 um) at which it takes at most maxSamples.
double raySamples(double chordMm, double stepMm);
double smallestStepMm(double chordMm, double maxSamples);

// what: the kernel, e.g. "DRR". Refuses (InvalidArgument, naming the step that fits) a ray of
// chordMm at stepMm whose samples, one loop pass each, the device would not all run.
Status checkRayLoopLimit(const vk::Context& ctx, const std::string& what, double chordMm, double stepMm);

}  // namespace af::render

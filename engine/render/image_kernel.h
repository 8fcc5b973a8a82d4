// Runs a compute kernel that reads one volume texture and writes one float per output pixel
// (projections, DRRs): records the dispatch between two timestamps, waits on its fence and
// reads the image back. Shared by the renderers so the submission code exists once.
#pragma once

#include "core/image.h"
#include "core/result.h"
#include "vk/image.h"
#include "vk/kernel.h"
#include "vk/volume_texture.h"

namespace af::render {

struct KernelTiming {
  double gpuMs = 0.0;    // timestamp queries around the dispatch
  double totalMs = 0.0;  // CPU wall time: record, submit, wait, read back
};

Result<Image> runVolumeImageKernel(const vk::Context& ctx, const vk::Kernel& kernel, const vk::VolumeTexture& tex,
                                   const vk::Sampler& sampler, const void* pushConstants, int width, int height,
                                   KernelTiming* timing);

}  // namespace af::render

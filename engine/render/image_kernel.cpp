#include "render/image_kernel.h"

#include <chrono>
#include <cstring>

#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::render {

Result<Image> runVolumeImageKernel(const vk::Context& ctx, const vk::Kernel& kernel, const vk::VolumeTexture& tex,
                                   const vk::Sampler& sampler, const void* push, int width, int height,
                                   KernelTiming* timing) {
  const auto start = std::chrono::steady_clock::now();
  const size_t bytes = size_t(width) * size_t(height) * sizeof(float);
  try {
    vk::Buffer output(ctx, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Readback);
    vk::TimestampQueries queries(ctx, 2);
    vk::OneShot once(ctx);
    queries.resetQueries(once.cmd());
    queries.write(once.cmd(), 0, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
    kernel.dispatch(once.cmd(),
                    {vk::DescriptorRef::sampledImage(tex.image.view(), sampler.handle()),
                     vk::DescriptorRef::storageBuffer(output)},
                    push, uint32_t((width + 7) / 8), uint32_t((height + 7) / 8));
    queries.write(once.cmd(), 1, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
    vk::memoryBarrier(once.cmd(), VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    once.submitAndWait();
    output.invalidate();
    Image image(width, height);
    std::memcpy(image.pixels.data(), output.mapped(), bytes);
    if (timing) {
      timing->gpuMs = queries.millisecondsBetween(0, 1);
      timing->totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    return image;
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, kernel.name() + " failed: " + e.what());
  }
}

}  // namespace af::render

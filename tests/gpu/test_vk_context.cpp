#include <catch2/catch.hpp>

#include <memory>

#include "gpu/gpu_fixture.h"
#include "vk/buffer.h"
#include "vk/frame_context.h"
#include "vk/commands.h"
#include "vk/image.h"
#include "vk/vk_check.h"

using namespace af;

TEST_CASE("validation canary: a deliberately invalid call is reported and counted", "[gpu][validation]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  const auto before = ctx.validationCounts();
  // Anisotropic filtering without enabling the samplerAnisotropy feature is a spec violation
  // (VUID-VkSamplerCreateInfo-anisotropyEnable-01070) that drivers accept silently.
  VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  info.anisotropyEnable = VK_TRUE;
  info.maxAnisotropy = 4.0f;
  { vk::Sampler bad(ctx, info); }
  const auto after = ctx.validationCounts();
  CHECK(after.errors > before.errors);
  bool named = false;
  for (const auto& m : ctx.recentValidationMessages())
    if (m.find("anisotropyEnable-01070") != std::string::npos) named = true;
  CHECK(named);
  ctx.acknowledgeValidationMessages({after.errors - before.errors, after.warnings - before.warnings});
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("context picks a Vulkan 1.3 device with timestamps", "[gpu]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  CHECK(ctx.properties().apiVersion >= VK_API_VERSION_1_3);
  CHECK(ctx.limits().timestampPeriod > 0.0f);
  CHECK(ctx.cmdPushDescriptorSet != nullptr);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("device override by name that matches nothing is a clear error", "[gpu]") {
  vk::ContextOptions options;
  options.device = "no-such-device-xyz";
  auto r = vk::Context::create(options);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::DeviceUnavailable);
  CHECK(r.error().message.find("no-such-device-xyz") != std::string::npos);
}

TEST_CASE("timestamps measure a submitted command buffer", "[gpu]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  vk::TimestampQueries q(ctx, 2);
  vk::OneShot once(ctx);
  q.resetQueries(once.cmd());
  q.write(once.cmd(), 0, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
  q.write(once.cmd(), 1, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT);
  once.submitAndWait();
  const double ms = q.millisecondsBetween(0, 1);
  CHECK(ms >= 0.0);
  CHECK(ms < 1000.0);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("an injected Vulkan failure surfaces as a typed error and leaks nothing", "[gpu][faults]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  vk::injectFaultAfter(2, VK_ERROR_OUT_OF_DEVICE_MEMORY);  // create succeeds, allocate fails
  bool threw = false;
  try {
    vk::Buffer b(ctx, 1024, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Upload);
  } catch (const vk::VulkanError& e) {
    threw = true;
    CHECK(e.result() == VK_ERROR_OUT_OF_DEVICE_MEMORY);
  }
  vk::injectFaultAfter(0, VK_SUCCESS);
  CHECK(threw);
  // Validation reports leaked objects at device destruction, so a leak fails main().
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("a frame context keeps retired objects until the GPU has finished the frame", "[gpu][vk]") {
  AF_REQUIRE_GPU();
  vk::FrameContext frame(test::gpu());
  auto alive = std::make_shared<int>(1);
  std::weak_ptr<int> watch = alive;
  VkCommandBuffer cmd = frame.begin();
  REQUIRE(cmd != VK_NULL_HANDLE);
  vk::Buffer buffer(test::gpu(), 256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::Readback);
  vkCmdFillBuffer(cmd, buffer.handle(), 0, 256, 7u);
  frame.retire(std::move(buffer));
  frame.retire(std::move(alive));
  CHECK(frame.retiredCount() == 2);
  frame.submit();
  CHECK(frame.pending());
  CHECK_FALSE(watch.expired());  // submitted, not yet waited on: still alive
  frame.wait();
  CHECK_FALSE(frame.pending());
  CHECK(frame.retiredCount() == 0);
  CHECK(watch.expired());
  // A frame begun and never submitted keeps what was retired during it until the next wait.
  frame.begin();
  auto kept = std::make_shared<int>(2);
  std::weak_ptr<int> watchKept = kept;
  frame.retire(std::move(kept));
  frame.wait();
  CHECK_FALSE(watchKept.expired());
  frame.reset();
  CHECK(watchKept.expired());
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

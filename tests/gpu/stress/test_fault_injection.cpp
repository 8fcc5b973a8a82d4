// Injected Vulkan failures (device lost, out of device / host memory) at every checked call of
// the fusion renderer's creation, layer upload and first two frames, one call site at a time
// (n = 1, 2, ... until a whole run passes without reaching the n-th call). Each must surface as
// a Result error with ErrorCode::DeviceLost or a caught vk::VulkanError carrying the injected
// VkResult: never a crash, never an untyped exception, and no validation message (leaks of the
// objects created before the failure are reported by the layer as errors at destruction, and
// main() checks the context's counts at the end of the binary as well).
#include <catch2/catch.hpp>

#include "gpu/fusion_scene.h"
#include "gpu_fixture.h"
#include "render/fusion_renderer.h"
#include "vk/vk_check.h"

using namespace af;

namespace {

enum class Outcome { Completed, TypedError, VulkanError };

Outcome runOnce(vk::Context& ctx, const Mesh& mesh, const Volume& tissue) {
  const auto g = test::smallCarm(20, 10, 48);
  FluoroBlendSettings blend;
  blend.temporalWeight = 0.5;
  try {
    auto renderer = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx);
    if (!renderer.ok()) {
      CHECK(renderer.error().code == ErrorCode::DeviceLost);
      return Outcome::TypedError;
    }
    if (auto s = renderer.value()->setMesh(&mesh); !s.ok()) {
      CHECK(s.error().code == ErrorCode::DeviceLost);
      return Outcome::TypedError;
    }
    render::SoftTissueLayer layer;
    layer.volume = &tissue;
    layer.slab = render::Slab{{0, 0, 0}, {0, 1, 0}, 30.0};
    if (auto s = renderer.value()->setSoftTissue(&layer); !s.ok()) {
      CHECK(s.error().code == ErrorCode::DeviceLost);
      return Outcome::TypedError;
    }
    for (int f = 0; f < 2; ++f) {
      const Image frame = test::testFluoroFrame(g.widthPx, g.heightPx, f);
      auto out = renderer.value()->render(g, &frame, blend, f == 0);
      if (!out.ok()) {
        CHECK(out.error().code == ErrorCode::DeviceLost);
        return Outcome::TypedError;
      }
    }
    return Outcome::Completed;
  } catch (const vk::VulkanError&) {
    return Outcome::VulkanError;
  }
}

}  // namespace

TEST_CASE("Injected Vulkan faults in fusion renderer creation and frames surface as typed errors",
          "[gpu][stress][faults]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  const Mesh mesh = test::sphereMesh({0, 0, 20}, 10, 8, 16);
  const Volume tissue = test::tissueBall({0, 0, 0}, 4.0);
  REQUIRE(runOnce(ctx, mesh, tissue) == Outcome::Completed);  // the unfaulted baseline
  for (VkResult fault : {VK_ERROR_DEVICE_LOST, VK_ERROR_OUT_OF_DEVICE_MEMORY, VK_ERROR_OUT_OF_HOST_MEMORY}) {
    int typed = 0, thrown = 0, sites = 0;
    for (int n = 1; n < 2000; ++n) {
      vk::injectFaultAfter(n, fault);
      Outcome o = Outcome::Completed;
      INFO("fault " << vk::resultName(fault) << " at checked call " << n);
      REQUIRE_NOTHROW(o = runOnce(ctx, mesh, tissue));
      // Still armed after a full run: the run had fewer than n checked calls. Done.
      const bool reached = o != Outcome::Completed;
      vk::injectFaultAfter(0, VK_SUCCESS);
      if (!reached) {
        sites = n - 1;
        break;
      }
      typed += o == Outcome::TypedError;
      thrown += o == Outcome::VulkanError;
    }
    WARN(vk::resultName(fault) << ": " << sites << " checked call sites, " << typed << " typed Result errors, "
                               << thrown << " VulkanError exceptions");
    CHECK(sites > 10);
    // After all that, the device still renders correctly.
    CHECK(runOnce(ctx, mesh, tissue) == Outcome::Completed);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

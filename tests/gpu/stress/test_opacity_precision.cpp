// Opacity correction alpha = 1 - exp(-tau * ds) as the shaders compute it (float,
// shaders/volume/classify.glsl oneMinusExpNeg, included by the probe kernel) against double, for step ratios 1e-4..10 and reference opacities
// 1e-6..1: relative error < 1e-3. A reference opacity a at unit step has tau = -ln(1 - a); at
// step ratio r the corrected opacity is 1 - (1 - a)^r.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "gpu_fixture.h"
#include "opacity_probe.comp.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/kernel.h"

using namespace af;

TEST_CASE("Opacity correction in float matches double to 1e-3 relative", "[gpu][stress][opacity]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  std::vector<float> inputs;
  std::vector<double> expected, ratios, alphas;
  for (int ri = 0; ri <= 50; ++ri) {            // step ratio 1e-4 .. 10, log spaced
    const double r = std::pow(10.0, -4.0 + 5.0 * ri / 50.0);
    for (int ai = 0; ai <= 60; ++ai) {          // reference opacity 1e-6 .. 1
      const double a = ai == 60 ? 1.0 : std::pow(10.0, -6.0 + 6.0 * ai / 60.0) * (ai == 59 ? 0.999999 : 1.0);
      // tau for unit ds; a = 1 is opaque: the largest float tau (exp(-huge) = 0).
      const double tau = a >= 1.0 ? 1e30 : -std::log1p(-a);
      inputs.push_back(float(tau));
      inputs.push_back(float(r));
      // Reference from the float inputs the shader really gets, in double.
      const double x = double(float(tau)) * double(float(r));
      expected.push_back(-std::expm1(-x));
      ratios.push_back(r);
      alphas.push_back(a);
    }
  }
  const uint32_t count = uint32_t(expected.size());
  vk::Buffer in(ctx, inputs.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Upload);
  vk::Buffer out(ctx, count * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Readback);
  std::memcpy(in.mapped(), inputs.data(), inputs.size() * sizeof(float));
  in.flush();
  vk::KernelDesc desc;
  desc.name = "opacity_probe";
  desc.spirv = k_opacity_probe_comp_spv;
  desc.spirvBytes = sizeof(k_opacity_probe_comp_spv);
  desc.bindings = {vk::BindingType::StorageBuffer, vk::BindingType::StorageBuffer};
  desc.pushConstantBytes = sizeof(uint32_t);
  vk::Kernel kernel(ctx, desc);
  {
    vk::OneShot once(ctx);
    kernel.dispatch(once.cmd(), {vk::DescriptorRef::storageBuffer(in), vk::DescriptorRef::storageBuffer(out)}, &count,
                    (count + 63) / 64);
    vk::memoryBarrier(once.cmd(), VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    once.submitAndWait();
  }
  out.invalidate();
  const float* got = out.as<float>();
  double worst = 0.0;
  size_t worstAt = 0;
  for (uint32_t i = 0; i < count; ++i) {
    const double rel = std::abs(double(got[i]) - expected[i]) / expected[i];
    if (!(rel <= worst)) {
      worst = rel;
      worstAt = i;
    }
  }
  // Also against the exact (double-input) correction 1 - (1 - a)^r, which adds the float
  // rounding of tau and r (about 1e-7 relative each).
  double worstExact = 0.0;
  for (uint32_t i = 0; i < count; ++i) {
    const double exact = alphas[i] >= 1.0 ? 1.0 : -std::expm1(ratios[i] * std::log1p(-alphas[i]));
    worstExact = std::max(worstExact, std::abs(double(got[i]) - exact) / exact);
  }
  INFO("worst relative error " << worst << " at r = " << ratios[worstAt] << ", a = " << alphas[worstAt]
                               << " (got " << got[worstAt] << ", want " << expected[worstAt] << "); vs exact "
                               << worstExact);
  WARN("opacity: " << count << " pairs, worst relative error " << worst << " (vs exact correction " << worstExact
                   << ")");
  CHECK(worst < 1e-3);
  CHECK(worstExact < 1e-3);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

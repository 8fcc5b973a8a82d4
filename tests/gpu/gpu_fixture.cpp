#include "gpu/gpu_fixture.h"

#include <cstdio>
#include <memory>

namespace af::test {

namespace {
std::unique_ptr<vk::Context> gContext;
std::string gError;
bool gTried = false;

void ensure() {
  if (gTried) return;
  gTried = true;
  vk::ContextOptions options;
  options.validation = true;
  auto ctx = vk::Context::create(options);
  if (ctx.ok()) {
    gContext = std::move(ctx).value();
    std::fprintf(stderr, "GPU tests on: %s (validation + synchronization validation on)\n",
                 gContext->deviceName().c_str());
  } else {
    gError = ctx.error().message;
    std::fprintf(stderr, "\n*** GPU TESTS CANNOT RUN: %s ***\n\n", gError.c_str());
  }
}
}  // namespace

bool gpuAvailable() {
  ensure();
  return gContext != nullptr;
}

vk::Context& gpu() {
  ensure();
  if (!gContext) FAIL("no Vulkan context: " << gError);
  return *gContext;
}

std::string validationReport(const vk::Context& ctx) {
  std::string s;
  for (const auto& m : ctx.recentValidationMessages()) s += m + "\n";
  return s.empty() ? "no validation messages" : s;
}

void destroyGpuContext() { gContext.reset(); }
int unexpectedValidationMessages() {
  // Of every context, the fixture's and those the code under test made (a live session's).
  const auto c = vk::Context::processValidationCounts();
  return c.errors + c.warnings;
}

}  // namespace af::test

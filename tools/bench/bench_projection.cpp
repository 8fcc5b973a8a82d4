// Benchmark: GPU MIP of the 256^3 angio phantom and GPU DRR of the 256 x 256 x 198 CT phantom at
// 512^2 on the current Vulkan device, for several step sizes, each against the CPU reference
// (double precision, all cores): run time against error. Prints one JSON object.
//   build/tools/bench/bench_projection [--size N] [--pixels P] [--repeat R]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/timing.h"
#include "core/parallel_projection.h"
#include "core/perspective_projection.h"
#include "render/drr_renderer.h"
#include "render/projection_renderer.h"
#include "sim/phantom.h"
#include "vk/context.h"
#include "vk/volume_texture.h"

using namespace af;

namespace {

struct ErrorStats {
  double maxAbs = 0.0, rms = 0.0;
};
ErrorStats compare(const Image& a, const Image& reference) {
  ErrorStats s;
  double sum = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = double(a.pixels[i]) - reference.pixels[i];
    s.maxAbs = std::max(s.maxAbs, std::abs(d));
    sum += d * d;
  }
  s.rms = std::sqrt(sum / double(a.pixels.size()));
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The C-arm at primary = secondary = 0 (DESIGN.md): source at -SOD y, detector at +(SID-SOD) y,
// columns along -x, rows along -z.
PerspectiveProjection frontalCarm(int pixels, double sidMm, double sodMm, double detectorMm, double stepMm) {
  PerspectiveProjection p;
  p.width = p.height = pixels;
  const double pitch = detectorMm / pixels;
  p.sourceMm = {0, -sodMm, 0};
  p.duMm = {-pitch, 0, 0};
  p.dvMm = {0, 0, -pitch};
  p.pixelOriginMm = Vec3(0, sidMm - sodMm, 0) - p.duMm * (0.5 * (pixels - 1)) - p.dvMm * (0.5 * (pixels - 1));
  p.stepMm = stepMm;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  int size = 256, pixels = 512, repeat = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--size")) size = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--pixels")) pixels = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeat")) repeat = std::max(1, std::atoi(argv[i + 1]));
  }
  auto ctx = vk::Context::create({});
  if (!ctx.ok()) { std::fprintf(stderr, "%s\n", ctx.error().message.c_str()); return 1; }
  nlohmann::json out;
  out["device"] = (*ctx)->deviceName();
  out["cpu_threads"] = std::thread::hardware_concurrency();
  out["pixels"] = pixels;

  // MIP of the angio phantom.
  sim::PhantomOptions angioOptions;
  angioOptions.size = size;
  const sim::Phantom angio = sim::generatePhantom(angioOptions).value();
  auto angioTex = vk::uploadVolume(**ctx, angio.volume).value();
  auto projector = render::ProjectionRenderer::create(**ctx).value();
  const double voxelMm = angio.volume.spacingMm().x;
  nlohmann::json mip = nlohmann::json::array();
  // Reference: the CPU ray caster at a quarter voxel.
  const ParallelProjection fine = makeParallelProjection(angio.volume, {0, 1, 0}, {0, 0, 1}, pixels, pixels, 0.25 * voxelMm).value();
  auto t0 = std::chrono::steady_clock::now();
  const Image mipReference = referenceProjection(angio.volume, fine, ProjectionMode::Maximum);
  out["mip_cpu_reference_ms_quarter_voxel"] = millisecondsSince(t0);
  const double range = angio.volume.valueRange().max - angio.volume.valueRange().min;
  for (double stepVoxels : {2.0, 1.0, 0.5, 0.25}) {
    const ParallelProjection setup = makeParallelProjection(angio.volume, {0, 1, 0}, {0, 0, 1}, pixels, pixels, stepVoxels * voxelMm).value();
    std::vector<double> gpuMs, totalMs;
    Image image;
    for (int r = 0; r < repeat; ++r) {
      render::ProjectionTiming timing;
      image = projector.render(angioTex, setup, ProjectionMode::Maximum, &timing).value();
      gpuMs.push_back(timing.gpuMs);
      totalMs.push_back(timing.totalMs);
    }
    t0 = std::chrono::steady_clock::now();
    const Image sameSamples = referenceProjection(angio.volume, setup, ProjectionMode::Maximum);
    const double cpuMs = millisecondsSince(t0);
    const ErrorStats vsFine = compare(image, mipReference), vsSame = compare(image, sameSamples);
    mip.push_back({{"step_voxels", stepVoxels}, {"gpu_ms_median", median(gpuMs)}, {"total_ms_median", median(totalMs)},
                   {"cpu_reference_ms", cpuMs},
                   {"max_abs_error_vs_same_samples_fraction_of_range", vsSame.maxAbs / range},
                   {"rms_error_vs_quarter_voxel_fraction_of_range", vsFine.rms / range},
                   {"max_abs_error_vs_quarter_voxel_fraction_of_range", vsFine.maxAbs / range}});
  }
  out["mip_angio"] = {{"grid", {angio.volume.dims().x, angio.volume.dims().y, angio.volume.dims().z}}, {"runs", mip}};

  // DRR of the CT phantom through the frontal C-arm (SID 1200, SOD 800, 300 mm detector).
  sim::PhantomOptions ctOptions;
  ctOptions.kind = sim::PhantomKind::Ct;
  ctOptions.size = size;
  const sim::Phantom ct = sim::generatePhantom(ctOptions).value();
  auto ctTex = vk::uploadVolume(**ctx, ct.volume).value();
  auto drr = render::DrrRenderer::create(**ctx).value();
  const auto att = AttenuationMap::fromHounsfield();
  t0 = std::chrono::steady_clock::now();
  const Image drrReference = referenceLineIntegrals(ct.volume, frontalCarm(pixels, 1200, 800, 300, 0.1), att);
  out["drr_cpu_reference_ms_step_0.1mm"] = millisecondsSince(t0);
  double maxDepth = 0.0;
  for (float v : drrReference.pixels) maxDepth = std::max(maxDepth, double(v));
  nlohmann::json drrRuns = nlohmann::json::array();
  for (double stepMm : {2.0, 1.0, 0.5, 0.25}) {
    const PerspectiveProjection p = frontalCarm(pixels, 1200, 800, 300, stepMm);
    std::vector<double> gpuMs, totalMs;
    Image image;
    for (int r = 0; r < repeat; ++r) {
      render::KernelTiming timing;
      image = drr.lineIntegrals(ctTex, ct.volume.voxelFromWorld(), p, att, &timing).value();
      gpuMs.push_back(timing.gpuMs);
      totalMs.push_back(timing.totalMs);
    }
    t0 = std::chrono::steady_clock::now();
    const Image cpuSame = referenceLineIntegrals(ct.volume, p, att);
    const double cpuMs = millisecondsSince(t0);
    const ErrorStats vsFine = compare(image, drrReference), vsSame = compare(image, cpuSame);
    drrRuns.push_back({{"step_mm", stepMm}, {"gpu_ms_median", median(gpuMs)}, {"total_ms_median", median(totalMs)},
                       {"cpu_reference_ms", cpuMs},
                       {"max_abs_error_vs_same_samples_fraction_of_max_depth", vsSame.maxAbs / maxDepth},
                       {"rms_error_vs_0.1mm_fraction_of_max_depth", vsFine.rms / maxDepth},
                       {"max_abs_error_vs_0.1mm_fraction_of_max_depth", vsFine.maxAbs / maxDepth}});
  }
  out["drr_ct"] = {{"grid", {ct.volume.dims().x, ct.volume.dims().y, ct.volume.dims().z}},
                   {"max_optical_depth", maxDepth}, {"runs", drrRuns}};
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

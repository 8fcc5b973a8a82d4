// angiofuse demo: the whole chain headless on generated phantoms. Writes volumes, images and
// timing.json to --out; prints the same summary on stdout.
#include <chrono>
#include <functional>
#include <memory>

#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "core/log.h"
#include "core/parallel_projection.h"
#include "io/image_io.h"
#include "io/transform_json.h"
#include "io/volume_reader.h"
#include "render/projection_renderer.h"
#include "sim/phantom.h"
#include "vk/context.h"
#include "vk/volume_texture.h"

namespace af::app {

namespace {

struct DemoArgs {
  std::string out = "demo-out";
  std::string size = "small";
};

// Runs named stages, recording wall time per stage in the timing JSON.
class StageTimer {
 public:
  template <typename F>
  auto run(const std::string& name, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    logInfo("demo: " + name);
    if constexpr (std::is_void_v<decltype(f())>) {
      f();
      record(name, start);
    } else {
      auto r = f();
      record(name, start);
      return r;
    }
  }
  nlohmann::json json() const { return stages_; }

 private:
  void record(const std::string& name, std::chrono::steady_clock::time_point start) {
    stages_[name + "_ms"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  nlohmann::json stages_ = nlohmann::json::object();
};

// The CT/MR ground truth of the demo: 6 degrees about an oblique axis and 8 mm.
Mat4 demoMovingFromFixed() {
  return rigidFromRotationVector(glm::normalize(Vec3(0.3, 1.0, 0.2)) * degToRad(6.0), {8.0, -5.0, 4.0});
}

}  // namespace

void registerDemoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Run the whole chain headless on generated phantoms");
  auto a = std::make_shared<DemoArgs>();
  cmd->add_option("--out", a->out, "output folder (created)");
  cmd->add_option("--size", a->size, "small (128 grid, quick) or seed (the seed paper's 256^3 / 256x256x198)")
      ->check(CLI::IsMember({"small", "seed"}));
  cmd->callback([a] {
    ensureDirectory(a->out);
    const std::string dir = a->out + "/";
    const int gridSize = a->size == "seed" ? 256 : 128;
    const int imageSize = a->size == "seed" ? 512 : 256;
    StageTimer timer;
    nlohmann::json result;
    result["size"] = a->size;
    result["out"] = a->out;

    auto phantom = [&](sim::PhantomKind kind, const Mat4& movingFromFixed) {
      sim::PhantomOptions o;
      o.kind = kind;
      o.size = gridSize;
      o.movingFromFixed = movingFromFixed;
      return unwrap(sim::generatePhantom(o));
    };
    const sim::Phantom angio = timer.run("phantom_angio", [&] { return phantom(sim::PhantomKind::Angio, Mat4(1.0)); });
    const sim::Phantom ct = timer.run("phantom_ct", [&] { return phantom(sim::PhantomKind::Ct, demoMovingFromFixed()); });
    const sim::Phantom mr = timer.run("phantom_mr", [&] { return phantom(sim::PhantomKind::Mr, demoMovingFromFixed()); });
    timer.run("write_volumes", [&] {
      check(io::writeVolume(angio.volume, dir + "angio.nii.gz"));
      check(io::writeVolume(angio.vesselMask, dir + "angio_vessel_mask.nii.gz"));
      check(io::writeVolume(ct.volume, dir + "ct.nii.gz"));
      check(io::writeVolume(mr.volume, dir + "mr.nii.gz"));
      check(io::writeTransformFile(demoMovingFromFixed(), dir + "ground_truth_moving_from_fixed.json"));
    });

    auto ctx = timer.run("vulkan_init", [&] { return unwrap(vk::Context::create({})); });
    result["device"] = ctx->deviceName();
    auto renderer = timer.run("pipelines", [&] { return unwrap(render::ProjectionRenderer::create(*ctx)); });
    auto texture = timer.run("upload_angio", [&] { return unwrap(vk::uploadVolume(*ctx, angio.volume)); });

    struct View { const char* name; Vec3 direction; };
    const View views[] = {{"mip_ap", {0, 1, 0}}, {"mip_lateral", {-1, 0, 0}}, {"mip_oblique", {0.5, 0.8, -0.33}}};
    nlohmann::json mips = nlohmann::json::array();
    const double stepMm = 0.5 * angio.volume.spacingMm().x;
    for (const View& view : views) {
      const ParallelProjection setup =
          unwrap(makeParallelProjection(angio.volume, view.direction, {0, 0, 1}, imageSize, imageSize, stepMm));
      render::ProjectionTiming timing;
      const Image image = timer.run(std::string(view.name), [&] {
        return unwrap(renderer.render(texture, setup, ProjectionMode::Maximum, &timing));
      });
      check(io::writePng(image, dir + view.name + ".png", io::autoWindow(image)));
      mips.push_back({{"file", std::string(view.name) + ".png"}, {"gpu_ms", timing.gpuMs}, {"total_ms", timing.totalMs},
                      {"width", imageSize}, {"height", imageSize}, {"step_mm", stepMm}});
    }
    result["mip"] = mips;
    result["timing"] = timer.json();
    writeJsonFile(result, dir + "timing.json");
    printResult(result);
  });
}

}  // namespace af::app

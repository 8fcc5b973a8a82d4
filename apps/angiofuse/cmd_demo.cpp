// angiofuse demo: the whole chain headless on generated phantoms: phantoms, MI registration of
// the CT to the 3DRA, vessel segmentation and mesh, GPU MIPs, and a fluoroscopy run with a
// moving C-arm and an advancing guidewire fused with the vessel mesh and a CT slab. Writes
// volumes, the mesh, images, the stencil-region masks of one frame, a scene file for
// `angiofuse render`, and timing.json to --out; prints the same summary on stdout.
#include <chrono>
#include <cstdio>
#include <memory>

#include "core/timing.h"
#include "apps/angiofuse/commands.h"
#include "apps/cli/cli_values.h"
#include "apps/angiofuse/json_output.h"
#include "apps/session/frame_helpers.h"
#include "apps/session/motion_schedule.h"
#include "apps/session/phantom_session.h"
#include "core/log.h"
#include "core/parallel_projection.h"
#include "geometry/carm_pose_json.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "io/transform_json.h"
#include "io/volume_reader.h"
#include "render/projection_renderer.h"
#include "scene/scene.h"
#include "vk/context.h"
#include "vk/volume_texture.h"

namespace af::app {

namespace {

struct DemoArgs {
  std::string out = "demo-out";
  std::string size = "small";
  int frames = 0;  // 0: 30 for seed size, 12 for small
};

// docs/INPUT_RANGES.md: `demo --frames`.
constexpr InputRange kDemoFramesRange{1.0, 1000.0, "frames",
                                      "the demo is a short tour: every frame is simulated, fused and timed", true};

// Runs named stages, recording wall time per stage.
class StageTimer {
 public:
  template <typename F>
  auto run(const std::string& name, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    logInfo("demo: " + name);
    if constexpr (std::is_void_v<decltype(f())>) {
      f();
      stages_[name + "_ms"] = millisecondsSince(start);
    } else {
      auto r = f();
      stages_[name + "_ms"] = millisecondsSince(start);
      return r;
    }
  }
  nlohmann::json json() const { return stages_; }

 private:
  nlohmann::json stages_ = nlohmann::json::object();
};

nlohmann::json writeMips(const vk::Context& ctx, const Volume& angio, int imageSize, const std::string& dir,
                         StageTimer& timer) {
  auto renderer = unwrap(render::ProjectionRenderer::create(ctx));
  auto texture = unwrap(vk::uploadVolume(ctx, angio));
  struct View { const char* name; Vec3 direction; };
  const View views[] = {{"mip_ap", {0, 1, 0}}, {"mip_lateral", {-1, 0, 0}}, {"mip_oblique", {0.5, 0.8, -0.33}}};
  nlohmann::json mips = nlohmann::json::array();
  const double stepMm = 0.5 * angio.spacingMm().x;
  for (const View& view : views) {
    const ParallelProjection setup = unwrap(makeParallelProjection(angio, view.direction, {0, 0, 1}, imageSize, imageSize, stepMm));
    render::ProjectionTiming timing;
    const Image image = timer.run(view.name, [&] { return unwrap(renderer.render(texture, setup, ProjectionMode::Maximum, &timing)); });
    check(io::writePng(image, dir + view.name + ".png", io::autoWindow(image)));
    mips.push_back({{"file", std::string(view.name) + ".png"}, {"gpu_ms", timing.gpuMs}, {"total_ms", timing.totalMs},
                    {"width", imageSize}, {"height", imageSize}, {"step_mm", stepMm}});
  }
  return mips;
}

}  // namespace

void registerDemoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Run the whole chain headless on generated phantoms");
  auto a = std::make_shared<DemoArgs>();
  cmd->add_option("--out", a->out, "output folder (created)");
  cmd->add_option("--size", a->size, "small (128 grid, 256^2 detector) or seed (256^3 / 256x256x198, 512^2)")
      ->check(CLI::IsMember({"small", "seed"}));
  cmd->add_option("--frames", a->frames, "fluoroscopy frames to fuse (default 12 small, 30 seed)")->check(inRange(kDemoFramesRange));
  cmd->callback([a] {
    ensureDirectory(a->out);
    const std::string dir = a->out + "/";
    const bool seed = a->size == "seed";
    const int frames = a->frames > 0 ? a->frames : (seed ? 30 : 12);
    StageTimer timer;
    nlohmann::json result;
    result["size"] = a->size;
    result["out"] = a->out;

    auto ctx = timer.run("vulkan_init", [&] { return unwrap(vk::Context::create({})); });
    result["device"] = ctx->deviceName();
    PhantomSessionOptions so;
    so.gridSize = seed ? 256 : 128;
    so.detectorWidthPx = so.detectorHeightPx = seed ? 512 : 256;
    so.registerVolumes = true;
    so.fluoroFrames = frames;
    so.sweepDeg = 20.0;  // the C-arm rotates 20 degrees over the first half of the run, then stays
    so.sweepFrames = std::max(2, frames / 2);
    auto session = timer.run("session", [&] { return unwrap(buildPhantomSession(*ctx, so)); });
    PhantomSession& s = *session;
    result["session_ms"] = s.timingsMs;
    result["registration"] = s.registration;
    result["segmentation"] = {{"lower", s.vessels.lower}, {"upper", s.vessels.upper},
                              {"vessel_voxels", s.vessels.hysteresis.vesselVoxels},
                              {"triangles", s.vessels.mesh.triangleCount()}, {"vertices", s.vessels.mesh.vertexCount()},
                              {"milliseconds", s.vessels.totalMs}};

    timer.run("write_volumes", [&] {
      check(io::writeVolume(s.angio.volume, dir + "angio.nii.gz"));
      check(io::writeVolume(s.angio.vesselMask, dir + "angio_vessel_mask.nii.gz"));
      check(io::writeVolume(s.ct.volume, dir + "ct.nii.gz"));
      check(io::writeTransformFile(s.trueMovingFromFixed, dir + "ground_truth_moving_from_fixed.json"));
      check(io::writeTransformFile(s.movingFromFixed, dir + "registered_moving_from_fixed.json", s.registration));
      check(io::writeMesh(s.vessels.mesh, dir + "vessels.ply"));
    });
    result["mip"] = writeMips(*ctx, s.angio.volume, seed ? 512 : 256, dir, timer);

    // The fused run: each frame's C-arm pose comes from the simulator (a primary sweep).
    auto fusion = unwrap(render::FusionRenderer::create(*ctx, so.detectorWidthPx, so.detectorHeightPx));
    check(fusion->setMesh(&s.vessels.mesh));
    const render::SoftTissueLayer layer = s.softTissueLayer();
    check(fusion->setSoftTissue(&layer));
    const FluoroBlendSettings blend = scene::Scene::defaultBlend();
    ensureDirectory(dir + "fused");
    nlohmann::json frameTimes = nlohmann::json::array();
    const auto runStart = std::chrono::steady_clock::now();
    for (int i = 0; i < frames; ++i) {
      const fluoro::SimulatedFrame sim = unwrap(s.fluoro->simulate(i));
      const auto t0 = std::chrono::steady_clock::now();
      // While the C-arm moves the layers follow it and the temporal filter restarts; once it
      // stands, only the fluoroscopy blend runs and the recursive filter accumulates.
      const bool moving = i < so.sweepFrames;
      render::FusionFrame fused = unwrap(fusion->render(sim.geometry, &sim.frame.image, blend, moving, moving));
      if (s.registrationUnconfirmed) markUnconfirmedRegistration(fused.rgb);
      const double fuseMs = millisecondsSince(t0);
      char name[64];
      std::snprintf(name, sizeof(name), "fused/frame_%03d.png", i);
      check(io::writePng(fused.rgb, dir + name, {0.0, 1.0}));
      if (i == 0) {
        check(io::writePng(sim.frame.image, dir + "fluoro_frame_000.png", {0.0, 1.0}));
        writeRegionMasks(unwrap(fusion->readStencil()), fused.rgb.width, fused.rgb.height, dir);
        geometry::CarmPose pose = s.pose;
        check(geometry::saveCarmPose(dir + "carm_frame_000.json", pose));
        // Has the (phantom) patient moved since the registration? The check of the first frame.
        auto motion = unwrap(MotionSchedule::forSession(*ctx, s, 1.0));
        check(motion->offer(sim.frame.image, pose, 0.0));
        unwrap(motion->runIdle(1e9));
        const MotionVerdict& v = motion->verdict();
        result["motion_check"] = {{"moved", v.moved}, {"verdict", v.text}, {"similarity", v.similarity},
                                  {"displacement_mm", v.displacementMm}, {"ms", motion->checkBusyMs().back()}};
      }
      frameTimes.push_back({{"frame", i}, {"carm_moving", moving}, {"layers_rendered", fused.timings.layersRendered},
                            {"guidewire_inserted_mm", sim.insertedMm}, {"drr_ms", sim.drrTotalMs}, {"fuse_ms", fuseMs},
                            {"fuse_gpu_ms", fused.timings.gpuTotalMs}, {"slices", fused.timings.slicesDrawn}});
    }
    timer.run("scene_file", [&] {
      // A scene of the first frame, for `angiofuse render --scene demo-out/scene.json`.
      scene::Scene sc;
      sc.carm = s.pose;
      sc.mesh = scene::MeshLayer{"vessels.ply"};
      scene::SoftTissueLayer st;
      st.file = "ct.nii.gz";
      st.movingFromFixed = s.movingFromFixed;
      st.transferFunction = s.transferFunction;
      st.slab = s.slab;
      sc.softTissue = st;
      sc.fluoro = scene::FluoroLayer{"fluoro_frame_000.png", 15.0};
      check(scene::saveScene(sc, dir + "scene.json"));
    });
    result["fused_run"] = {{"frames", frames}, {"wall_ms", millisecondsSince(runStart)}, {"per_frame", frameTimes}};
    result["timing"] = timer.json();
    writeJsonFile(result, dir + "timing.json");
    printResult(result);
  });
}

}  // namespace af::app

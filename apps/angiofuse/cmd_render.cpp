// angiofuse render --scene SCENE.json --out IMAGE.png: one fused frame, headless.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "apps/angiofuse/view_options.h"
#include "apps/session/frame_helpers.h"
#include "io/image_io.h"
#include "render/volume/volume_renderer.h"
#include "scene/scene_loader.h"
#include "vk/context.h"

namespace af::app {

namespace {
struct SceneRenderArgs {
  std::string scene, out, masks, view = "fused";
};

// The scene's volume view (scene.h "volume_view") through the general volume renderer.
void renderVolumeView(const SceneRenderArgs& a, const scene::Scene& s, const scene::SceneResources& resources) {
  if (!a.masks.empty()) throw CommandError("render: --masks belongs to the fused view (no --view volume)");
  scene::VolumeViewSetup setup = unwrap(scene::loadVolumeView(s, resources));
  auto ctx = unwrap(vk::Context::create({}));
  auto renderer = unwrap(render::VolumeRenderer::create(*ctx));
  check(renderer->setVolume(setup.volume));
  const render::VolumeFrame frame =
      unwrap(renderer->renderImage(*setup.camera, setup.render.settings, setup.camera->width(), setup.camera->height()));
  check(io::writePng(displayRgb(frame.rgba, setup.render.settings, setup.render.windowGiven), a.out, {0.0, 1.0}, 8));
  const render::VolumeRenderSettings& rs = setup.render.settings;
  nlohmann::json r = {{"out", a.out},
                      {"view", "volume"},
                      {"width", frame.rgba.width},
                      {"height", frame.rgba.height},
                      {"mode", render::compositeModeName(rs.mode)},
                      {"method", rs.method == render::RenderMethod::Slicing ? "slicing" : "raycast"},
                      {"step_mm", rs.stepMm},
                      {"gpu_ms", frame.stats.gpuMs},
                      {"total_ms", frame.stats.totalMs},
                      {"samples_taken", frame.stats.samplesTaken},
                      {"device", ctx->deviceName()}};
  if (rs.mode == render::CompositeMode::Dvr) r["tf"] = setup.render.tfName;
  printResult(r);
}

}  // namespace

void registerRenderCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("render", "Render a scene (mesh + slab + fluoroscopy) headless to PNG");
  auto a = std::make_shared<SceneRenderArgs>();
  cmd->add_option("--scene", a->scene, "scene JSON (see engine/scene/scene.h)")->required();
  cmd->add_option("--out", a->out, "output PNG")->required();
  cmd->add_option("--masks", a->masks, "also write the three stencil-region masks to this folder");
  cmd->add_option("--view", a->view, "fused (the C-arm fused view, default) | volume (the scene's \"volume_view\")")
      ->check(CLI::IsMember({"fused", "volume"}));
  cmd->callback([a] {
    checkOutputOption("render", "--out", a->out);
    const scene::Scene s = unwrap(scene::loadScene(a->scene));
    if (a->view == "volume" && !s.volumeView) throw CommandError("render: --view volume: the scene '" + a->scene + "' has no \"volume_view\"");
    scene::SceneResources resources = unwrap(scene::loadSceneResources(s));
    if (a->view == "volume") return renderVolumeView(*a, s, resources);
    auto ctx = unwrap(vk::Context::create({}));
    auto renderer = unwrap(scene::SceneRenderer::create(*ctx, s, resources));
    std::optional<Image> frame = resources.stillFrame;
    if (!frame && resources.fluoro) {
      auto next = unwrap(resources.fluoro->next());
      if (next) frame = std::move(next->image);
    }
    if (!frame) frame = Image(s.carm.detectorWidthPx, s.carm.detectorHeightPx);  // no fluoroscopy: black
    render::FusionFrame out = unwrap(renderer->renderFrame(s, &*frame));
    // A registration that is not confirmed is shown as such (registration/verdict.h).
    const bool unconfirmed = s.softTissue && s.softTissue->registrationUnconfirmed();
    if (unconfirmed) {
      markUnconfirmedRegistration(out.rgb);
      std::fprintf(stderr, "render: the soft-tissue registration is not confirmed (%s); the frame is marked\n",
                   s.softTissue->registrationVerdict.c_str());
    }
    check(io::writePng(out.rgb, a->out, {0.0, 1.0}));
    const std::vector<uint8_t> stencil = unwrap(renderer->fusion().readStencil());
    if (!a->masks.empty()) writeRegionMasks(stencil, out.rgb.width, out.rgb.height, a->masks);
    size_t counts[3] = {0, 0, 0};
    for (uint8_t v : stencil) ++counts[std::min<uint8_t>(v, 2)];
    const render::FusionTimings& t = out.timings;
    printResult({{"out", a->out},
                 {"width", out.rgb.width},
                 {"height", out.rgb.height},
                 {"device", ctx->deviceName()},
                 {"region_pixels", {{"background", counts[0]}, {"vessel", counts[1]}, {"slab", counts[2]}}},
                 {"slices_drawn", t.slicesDrawn},
                 {"slices_culled", t.slicesCulled},
                 {"gpu_ms", {{"mesh", t.meshMs}, {"slab", t.slabMs},
                             {"blend", t.blendMs}, {"copy", t.copyMs}, {"total", t.gpuTotalMs}}},
                 {"cpu_ms", t.cpuTotalMs},
                 {"registration", {{"verdict", s.softTissue ? s.softTissue->registrationVerdict : ""},
                                   {"unconfirmed", unconfirmed}}}});
  });
}

}  // namespace af::app

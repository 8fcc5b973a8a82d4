// Preset defaults (render/volume/tf_presets.h, PresetDefaults): each shipped preset carries the
// DVR settings measured fastest at 40 dB or more on its kind of data, a render description takes
// them wherever it gives none, and anything given explicitly wins.
#include <catch2/catch.hpp>

#include "reference_test_util.h"
#include "render/volume/render_spec.h"
#include "render/volume/tf_presets.h"

using namespace af;
using namespace af::render;
using namespace af::render::reference::test;

namespace {

// A CT-like volume in HU: the hu presets need no automatic thresholds.
const Volume& ctVolume() {
  static const Volume v = makeVolume({16, 16, 16}, unitGrid(), [](auto i, auto j, auto) { return i < 8 ? -1000.0 : 40.0 * double(j); });
  return v;
}

}  // namespace

TEST_CASE("every shipped preset carries measured defaults within the valid ranges", "[render][presets]") {
  for (const std::string& name : transferPresetNames()) {
    if (name == "auto" || name == "angioscopy") continue;  // auto is 3dra; angioscopy: the endoscope's own defaults
    INFO("preset " << name);
    if (name == "3dra" || name == "mra") continue;  // relative units: loaded on a vessel volume by the CLI test
    auto p = loadTransferPreset(name, ctVolume());
    REQUIRE(p.ok());
    REQUIRE(p->defaults.stepMm);
    REQUIRE(p->defaults.classification);
    CHECK(checkRange(*p->defaults.stepMm, kRayStepMmRange, "step").ok());
  }
}

TEST_CASE("a render description takes the preset's defaults where it gives none, and its own where it does",
          "[render][presets]") {
  const PresetDefaults bone = loadTransferPreset("bone", ctVolume()).value().defaults;
  RenderSpec spec;
  spec.tf = "bone";
  auto r = resolveRenderSpec(spec, ctVolume());
  REQUIRE(r.ok());
  CHECK(r->settings.stepMm == *bone.stepMm);
  CHECK(r->settings.classification == *bone.classification);
  CHECK_THAT(r->defaultsApplied, Catch::Contains("preset bone") && Catch::Contains("step_mm"));

  spec.stepMm = 0.3;
  spec.classification = "pre";
  r = resolveRenderSpec(spec, ctVolume());
  REQUIRE(r.ok());
  CHECK(r->settings.stepMm == 0.3);
  CHECK(r->settings.classification == Classification::Pre);
  CHECK(r->defaultsApplied.empty());

  // Only the step given: the classification still comes from the preset.
  spec.classification.reset();
  r = resolveRenderSpec(spec, ctVolume());
  REQUIRE(r.ok());
  CHECK(r->settings.classification == *bone.classification);
  CHECK_THAT(r->defaultsApplied, Catch::Contains("classification") && !Catch::Contains("step_mm"));

  // Other modes do not classify with the preset: the global defaults.
  RenderSpec mip;
  mip.mode = "mip";
  mip.tf = "bone";
  r = resolveRenderSpec(mip, ctVolume());
  REQUIRE(r.ok());
  CHECK(r->settings.stepMm == kDefaultStepMm);
  CHECK(r->defaultsApplied.empty());

  // Iso with its search between samples (on by default) takes a coarser step of its own; with
  // the search off, or a step given, the global default or the given step.
  RenderSpec iso;
  iso.mode = "iso";
  iso.iso = 100.0;
  r = resolveRenderSpec(iso, ctVolume());
  REQUIRE(r.ok());
  CHECK(r->settings.stepMm == kDefaultIsoStepMm);
  CHECK(r->settings.isoRefineStepMm == kDefaultIsoRefineMm);
  CHECK_THAT(r->defaultsApplied, Catch::Contains("iso") && Catch::Contains("step_mm 1"));
  iso.isoRefineMm = 0.0;
  r = resolveRenderSpec(iso, ctVolume());
  REQUIRE(r.ok());
  CHECK(r->settings.stepMm == kDefaultStepMm);
  CHECK(r->settings.isoRefineStepMm == 0.0);
  CHECK(r->defaultsApplied.empty());
  iso.isoRefineMm = 0.1;
  iso.stepMm = 0.3;
  r = resolveRenderSpec(iso, ctVolume());
  REQUIRE(r.ok());
  CHECK(r->settings.stepMm == 0.3);
  CHECK(r->defaultsApplied.empty());

  // An inline function without defaults: the global defaults.
  RenderSpec inlineTf;
  inlineTf.inlineTf = nlohmann::json::parse(R"([{"value": 0, "extinction_per_mm": 0}, {"value": 500, "extinction_per_mm": 1}])");
  r = resolveRenderSpec(inlineTf, ctVolume());
  REQUIRE(r.ok());
  CHECK(r->settings.stepMm == kDefaultStepMm);
  CHECK(r->settings.classification == Classification::Post);

  // A spec round-trips through JSON with its unset fields unset.
  auto back = renderSpecFromJson(renderSpecToJson(RenderSpec{}), "render", "");
  REQUIRE(back.ok());
  CHECK_FALSE(back->stepMm);
  CHECK_FALSE(back->classification);
}

TEST_CASE("bad preset defaults are refused naming the key", "[render][presets][json]") {
  auto refused = [](const std::string& defaults, const std::string& fragment) {
    const nlohmann::json j = nlohmann::json::parse(R"({"units": "hu", "points": [{"value": 0}, {"value": 1}], "defaults": )" +
                                                   defaults + "}");
    auto p = transferPresetFromJson(j, ctVolume(), "tf");
    REQUIRE_FALSE(p.ok());
    INFO(p.error().message);
    CHECK(p.error().message.find(fragment) != std::string::npos);
  };
  refused(R"({"step_mm": 0})", "step_mm");
  refused(R"({"step_mm": "fine"})", "step_mm");
  refused(R"({"classification": "early"})", "classification");
  refused(R"({"shading": true})", "shading");
  refused(R"([0.5])", "defaults must be an object");
  auto good = transferPresetFromJson(nlohmann::json::parse(R"({"units": "hu", "points": [{"value": 0}, {"value": 1}],
      "defaults": {"classification": "preintegrated", "step_mm": 0.7, "measured": "test"}})"),
                                     ctVolume(), "tf");
  REQUIRE(good.ok());
  CHECK(*good->defaults.stepMm == 0.7);
  CHECK(*good->defaults.classification == Classification::Preintegrated);
}

// A volume rendering as the user describes it, by names and numbers (the command line's vr
// options, a scene file's "volume_view"), and its one resolution against a volume: the transfer
// function preset or file placed on the volume, the display window defaulting to the volume's
// range, the iso and CVP thresholds to its automatic vessel wall threshold. The command line and
// the scene file go through the same resolution, so one description renders the same image.
//
// JSON (every key optional; unknown keys are errors):
//   {"mode": "dvr"|"mip"|"minip"|"xray"|"xraysum"|"cvp"|"iso", "method": "raycast"|"slicing",
//    "tf": "auto" | a preset name | a TF file (relative to the scene's folder) | [points] | {preset object},
//    "classification": "pre"|"post"|"preintegrated", "interpolation": "nearest"|"linear"|"cubic",
//    "gradient": "central"|"sobel", "step_mm": S, "early_termination": 0.0009765625,
//    "shading": false, "depth_shading": 0.0, "skipping": true, "adaptive_bound": true, "window": [low, high],
//    "iso": value, "iso_refine_mm": 0.05, "cvp_threshold": value,
//    "adaptive": {"full_resolution_mm": 10, "max_step_mm": 2, "opacity_correction": true},
//    "clip_planes": [{"normal": [x, y, z], "offset": c}, ...]}     (n . x <= c keeps x)
// Without "classification" or "step_mm", DVR takes its preset's defaults (tf_presets.h,
// PresetDefaults: the fastest settings at 40 dB or more on that kind of data), every other mode,
// and a preset without defaults, post-classification and kDefaultStepMm (iso with its search on:
// kDefaultIsoStepMm).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/volume.h"
#include "geometry/camera.h"
#include "render/volume/render_settings.h"

namespace af::render {

inline constexpr double kDefaultStepMm = 0.5;
// Iso: the search between samples (render_settings.h, isoRefineStepMm) on by default down to
// 0.05 mm, so a surface thinner than the step is found, and without "step_mm" a 1 mm step: on
// avm_angio 50 dB against the 0.02 mm reference for about 1.25x the time the plain 0.5 mm
// lattice took at 35 dB (docs/BENCHMARKS.md, "Iso search between samples").
inline constexpr double kDefaultIsoRefineMm = 0.05;
inline constexpr double kDefaultIsoStepMm = 1.0;

struct RenderSpec {
  std::string mode = "dvr", method = "raycast", tf = "auto", interpolation = "linear", gradient = "central";
  std::optional<std::string> classification;  // absent: the preset's default, else post
  nlohmann::json inlineTf;  // a transfer function given inline (null: `tf` names a preset or a file)
  std::optional<double> stepMm;  // absent: the preset's default, else kDefaultStepMm
  double earlyTermination = 1.0 / 1024.0, depthShading = 0.0;
  std::optional<std::array<double, 2>> window;
  std::optional<double> iso, cvpThreshold;
  double isoRefineMm = kDefaultIsoRefineMm;  // 0: off
  bool shading = false, skipping = true;
  bool adaptiveBound = true;  // with skipping: VolumeRenderSettings::adaptiveResultBound
  AdaptiveSampling adaptive;
  std::vector<HalfSpace> clipPlanes;
};

struct ResolvedRender {
  VolumeRenderSettings settings;
  std::string tfName;
  bool windowGiven = false;
  // What the preset's defaults set ("preset 3dra: step_mm 0.5, classification post"); empty when
  // none applied (every setting given, or a preset without defaults).
  std::string defaultsApplied;
};
// Errors name the field ("mode", "tf", "window", ...).
Result<ResolvedRender> resolveRenderSpec(const RenderSpec& spec, const Volume& volume);

// Parses the JSON above; `what` names the object in messages, baseDir resolves a relative TF file.
Result<RenderSpec> renderSpecFromJson(const nlohmann::json& json, const std::string& what, const std::string& baseDir);

// The JSON of a spec (renderSpecFromJson reads it back to the same spec; a TF file stays as its
// resolved path).
nlohmann::json renderSpecToJson(const RenderSpec& spec);

// The orbit camera's centre (the volume's centre unless centreGiven) and fit radius (the
// bounding sphere of the volume's extent), as vr and the scene's volume view place it.
void fitOrbitToVolume(const Volume& volume, geometry::OrbitParams& params, bool centreGiven);

}  // namespace af::render

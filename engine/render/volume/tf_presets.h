// Transfer-function presets (assets/tf/*.json, embedded at build time so the binary needs no
// asset folder): 3dra, cta, bone, soft_tissue, mra, and "auto", the 3DRA preset placed by the
// volume's automatic vessel thresholds (segmentation/thresholds.h). A preset in "hu" units is
// used as written; one in "vessel" units is relative to the volume: value 0 = its background
// mode, 1/2 = its vessel wall threshold (the hysteresis lower threshold, which already clears
// tissue classes such as bone), 1 = its vessel (contrast) mode, linear in between and beyond,
// so one preset serves scanners of any intensity scale. One in "contrast" units is linear between
// the background mode (0) and the vessel mode (1) alone, so 1/2 is the half-maximum between the
// lumen and its background, the full-width-at-half-maximum wall of vessel sizing (angioscopy's
// preset: picks and rulers measure the lumen there).
//
// A transfer-function file (--tf TF.json) is either a bare array of points (DESIGN.md, "Volume
// rendering model") or an object like the presets: {"points": [...], "units": "hu"|"physical"|
// "vessel"|"contrast", "gradient_opacity": [{"gradient_per_mm", "factor"}...], "widgets": [...]};
// unknown keys are errors. "widgets" (render/transfer_widgets.h) make it a 2-D function; they are in
// physical units only, and without "points" the 1-D function is transparent over their range.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/volume.h"
#include "render/volume/render_settings.h"

namespace af::render {

// The DVR settings a preset's data render best with: the fastest ray-cast settings at 40 dB or
// more against the reference on a volume of that kind (docs/BENCHMARKS.md, "Preset defaults"),
// used wherever the user gives none (render_spec.h). JSON: "defaults": {"classification":
// "post"|"preintegrated"|"pre", "step_mm": S, "measured": "where the figures come from"}.
struct PresetDefaults {
  std::optional<Classification> classification;
  std::optional<double> stepMm;
  bool empty() const { return !classification && !stepMm; }
};

struct TransferPreset {
  TransferFunction transferFunction;
  std::vector<GradientOpacityPoint> gradientOpacity;
  TransferWidgets widgets;
  PresetDefaults defaults;
  std::string name;    // preset name, or the file path
  std::string units;   // "hu", "physical", "vessel" or "contrast"
  double backgroundValue = 0.0, wallValue = 0.5, vesselValue = 1.0;  // the volume's, when units are relative
};

// The physical value of relative value r under the preset's three anchors.
double placeRelativeValue(double r, const TransferPreset& preset);

std::vector<std::string> transferPresetNames();  // including "auto"

// A preset name or a TF.json path, resolved for this volume.
Result<TransferPreset> loadTransferPreset(const std::string& nameOrPath, const Volume& volume);
// The same from parsed JSON (a preset body or a file's content); `what` names it in messages.
Result<TransferPreset> transferPresetFromJson(const nlohmann::json& json, const Volume& volume, const std::string& what);

}  // namespace af::render

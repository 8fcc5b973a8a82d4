// Command-line options shared by the volume-viewing commands (vr, and the commands that build
// on the volume renderer): the camera (a C-arm pose, or the orbit camera about the volume) and
// the rendering settings (mode, transfer function, classification, interpolation, step,
// shading, skipping). Ranges are checked where the values are parsed, naming the option.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "core/volume.h"
#include "geometry/camera.h"
#include "render/volume/render_settings.h"
#include "render/volume/render_spec.h"
#include "render/volume/tf_presets.h"

namespace af::app {

struct CameraArgs {
  std::string carm, calibration;
  double azimuthDeg = 0.0, elevationDeg = 0.0, rollDeg = 0.0, fovDeg = 30.0, distanceMm = 0.0;
  std::vector<double> center;
  bool ortho = false;
  int width = 512, height = 512;
};
void addCameraOptions(CLI::App* cmd, CameraArgs& a);
// The camera for this volume; frameTurnDeg turns the orbit (or the C-arm's primary angle) by
// that many degrees (the --frames sequence). Throws CommandError naming the option.
std::unique_ptr<geometry::Camera> makeCamera(const std::string& command, const CameraArgs& a, const Volume& volume,
                                             double frameTurnDeg = 0.0);

struct RenderArgs {
  std::string mode = "dvr", method = "raycast", tf = "auto", interpolation = "linear", gradient = "central";
  std::string classification;  // empty: not given (the preset's default, else post)
  double stepMm = 0.0;         // 0: not given (the preset's default, else 0.5); --step-mm refuses 0
  double earlyTermination = 1.0 / 1024.0, depthShading = 0.0;
  double isoRefineMm = render::kDefaultIsoRefineMm;
  std::vector<double> window;
  std::vector<double> iso, cvpThreshold;  // optional single values
  bool shading = false, noSkipping = false, alwaysBound = false;
};
void addRenderOptions(CLI::App* cmd, RenderArgs& a);
using render::ResolvedRender;
// Through render::resolveRenderSpec, the resolution the scene file's volume view uses too.
ResolvedRender makeRenderSettings(const std::string& command, const RenderArgs& a, const Volume& volume);

// The rendered RGB as vr writes it; for xraysum without a window the grey is re-windowed over
// the image's own optical depths (their range is not known before rendering).
Image displayRgb(const Image& rgba, const render::VolumeRenderSettings& s, bool windowGiven);

}  // namespace af::app

// Command-line options shared by the angioscopy commands (endoscope, pick, fly): the endoscopic
// camera of DESIGN.md ("Cameras": --eye, --dir, --up, --fov-deg, --width, --height, --near-mm) and
// the transfer function (default: the volume's automatic angioscopy preset, the lumen
// transparent and the wall opaque). Values are checked where they are parsed, naming the option.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/volume.h"
#include "geometry/camera.h"
#include "render/volume/tf_presets.h"

namespace af::app {

struct EndoscopeCameraArgs {
  std::vector<double> eye, dir, up{0.0, 0.0, 1.0};
  double fovDeg = 60.0, nearMm = 0.1;
  int width = 512, height = 512;
};
// withImage: also --fov-deg, --width, --height and --near-mm (pick needs only the ray).
void addEndoscopeCameraOptions(CLI::App* cmd, EndoscopeCameraArgs& a, bool withImage);
// The pinhole parameters; throws CommandError naming the option.
geometry::PinholeParams makeEndoscopeParams(const std::string& command, const EndoscopeCameraArgs& a);

void addAngioscopyTfOption(CLI::App* cmd, std::string& tf);
// --tf resolved for the volume ("" or "angioscopy": the angioscopy preset).
render::TransferPreset loadAngioscopyTf(const std::string& command, const std::string& tf, const Volume& volume);

}  // namespace af::app

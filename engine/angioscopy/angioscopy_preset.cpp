#include "angioscopy/angioscopy_preset.h"

#include <algorithm>

namespace af::angioscopy {

Result<render::TransferPreset> angioscopyTransferPreset(const Volume& volume, const std::string& nameOrPath) {
  return render::loadTransferPreset(nameOrPath.empty() ? kAngioscopyPresetName : nameOrPath, volume);
}

render::VolumeRenderSettings angioscopySettings(const Volume& volume, const render::TransferPreset& preset) {
  render::VolumeRenderSettings s;
  s.mode = render::CompositeMode::Dvr;
  s.classification = render::Classification::Post;
  s.interpolation = render::Interpolation::Linear;
  s.transferFunction = preset.transferFunction;
  s.gradientOpacity = preset.gradientOpacity;
  s.widgets = preset.widgets;
  const Vec3 sp = volume.spacingMm();
  s.stepMm = std::clamp(0.5 * std::min({sp.x, sp.y, sp.z}), 1e-3, 100.0);
  // Adaptive sampling pays for texture slicing (2.7x faster at equal error inside a vessel of
  // avm_angio) but not for ray casting there, whose rays end at the wall within 10 mm
  // (bench_angioscopy): it is off here, and the callers turn it on for slicing.
  s.adaptive.enabled = false;
  s.adaptive.fullResolutionMm = 10.0;
  s.adaptive.maxStepMm = 4.0 * s.stepMm;
  s.depthShading = 0.5;
  s.depthNearMm = 0.0;
  s.depthFarMm = 60.0;
  return s;
}

}  // namespace af::angioscopy

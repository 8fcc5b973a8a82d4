#include "apps/session/cpu_fluoro_path.h"

namespace af::app {

Image CpuFluoroPath::render(const Image& raw, const FluoroBlendSettings& blend) {
  if (state_.size() != raw.pixels.size()) state_.clear();
  referenceTemporalFilter(raw, blend.temporalWeight, state_);
  if (layer_.width != raw.width || layer_.height != raw.height) {
    layer_ = Image(raw.width, raw.height, 4);
    stencil_.assign(size_t(raw.width) * size_t(raw.height), uint8_t(FusionRegion::Background));
  }
  // The unsharp mask costs most of the frame: only when the background region shows it.
  const bool processedShown = blend.regions[size_t(FusionRegion::Background)].useProcessed;
  const Image processed = processedShown ? referenceUnsharp(state_, raw.width, raw.height, blend.sharpenAmount) : raw;
  return referenceRegionBlend(layer_, stencil_, raw, processed, blend);
}

}  // namespace af::app

// The live image without a GPU: the fluoroscopy processing of the fusion pass's blend
// (recursive temporal filter, unsharp mask, the background region's weights and tint) done on
// the CPU with the double-precision references of core/fluoro_reference.h, which the GPU blend
// is tested against. The live session shows these frames while no device is usable, so they
// match the GPU fluoroscopy-only frames (tests/gpu/test_live_session.cpp measures how closely).
#pragma once

#include <vector>

#include "core/fluoro_reference.h"
#include "core/image.h"

namespace af::app {

class CpuFluoroPath {
 public:
  // One live frame (1 channel, [0, 1]) to RGB (3 channels). The first frame after reset()
  // starts the recursive filter from the raw frame, as the GPU's resetTemporal does.
  Image render(const Image& raw, const FluoroBlendSettings& blend);
  void reset() { state_.clear(); }

 private:
  std::vector<double> state_;
  Image layer_;                   // the absent 3-D layers: transparent black
  std::vector<uint8_t> stencil_;  // every pixel in the background region
};

}  // namespace af::app

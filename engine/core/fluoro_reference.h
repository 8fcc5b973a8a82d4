// CPU references (double precision) of the fluoroscopy processing and the per-region blend of
// the fusion pass (shaders/render/fluoro_blend.frag, which keeps the filter's history after
// sharpening: the same result for a linear filter, checked against these references).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/image.h"
#include "core/input_range.h"

namespace af {

// Stencil labels written by the fusion pass.
enum class FusionRegion : uint8_t { Background = 0, Vessel = 1, Slab = 2 };

// The blend's ranges (docs/INPUT_RANGES.md: a scene's "blend"), checked where the scene is read and
// again when the fused frame is set up. The temporal weight is in (0, 1], open at 0.
inline constexpr InputRange kRegionBlendWeightRange{-10.0, 10.0, "",
                                                    "a gain on the layer or the fluoroscopy; negative subtracts; "
                                                    "beyond 10 every pixel saturates"};
inline constexpr InputRange kSharpenAmountRange{0.0, 20.0, "",
                                                "the unsharp-mask gain: 0 is none; beyond 20 the noise is all that "
                                                "shows"};
inline constexpr InputRange kFluoroTintRange{0.0, 10.0, "", "a gain on one colour channel of the fluoroscopy"};

// Weights of one region: out = layerWeight * layer + fluoroWeight * fluoro * tint.
struct RegionBlend {
  double layerWeight = 1.0;
  double fluoroWeight = 1.0;
  bool useProcessed = false;  // temporally smoothed and sharpened frame instead of the raw one
};

struct FluoroBlendSettings {
  std::array<RegionBlend, 3> regions{};  // indexed by FusionRegion
  std::array<double, 3> tint{1.0, 1.0, 1.0};
  double temporalWeight = 0.5;  // recursive filter: weight of the newest frame, (0, 1]
  double sharpenAmount = 1.0;   // unsharp-mask gain, >= 0
};

// state = a * raw + (1 - a) * state (state empty: initialised to raw).
void referenceTemporalFilter(const Image& raw, double newFrameWeight, std::vector<double>& state);
// processed = clamp(state + k (state - binomial3x3(state)), 0, 1), clamp-to-edge borders.
Image referenceUnsharp(const std::vector<double>& state, int width, int height, double amount);
// Final RGB (3 channels) from the layer colour (4 channels, premultiplied), stencil labels and
// both fluoroscopy images, clamped to [0, 1].
Image referenceRegionBlend(const Image& layer, const std::vector<uint8_t>& stencil, const Image& raw,
                           const Image& processed, const FluoroBlendSettings& settings);

}  // namespace af

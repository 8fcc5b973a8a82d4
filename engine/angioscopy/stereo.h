// Stereo pairs for the endoscopic view (seed 002's stereoscopic display): two off-axis pinhole
// cameras whose eyes sit eyeSeparationMm apart along the centre camera's right vector, with the
// same forward and up vectors and image planes, their principal points shifted so that points
// at convergenceMm in front of the centre eye fall on the same pixel in both (zero parallax
// there; nearer points stand out of the screen, farther ones behind it). Parallel axes and
// shifted frusta, not toed-in cameras, so the eyes see no vertical parallax.
//
// Left eye: E - (e/2) r with shift -e / (2 c s); right eye: E + (e/2) r with shift +e / (2 c s)
// (s the pinhole's tangent per pixel, geometry/camera.h).
//
// Composition: side by side (left | right, 2W x H), or a red-cyan anaglyph in grey (red from the
// left eye's luminance, green and blue from the right's): the angioscopy colours are mostly red,
// which a colour anaglyph would show to one eye only.
#pragma once

#include <string>

#include "core/image.h"
#include "core/input_range.h"
#include "geometry/camera.h"

namespace af::angioscopy {

enum class StereoLayout { SideBySide, Anaglyph };
Result<StereoLayout> stereoLayoutFromName(const std::string& name);  // "sbs", "anaglyph"

// The stereo geometry a user gives (docs/INPUT_RANGES.md; `endoscope --eye-separation-mm`,
// `--convergence-mm`); makeStereoPair takes (0, 1000] and (0, 1e6] mm.
inline constexpr InputRange kEyeSeparationMmRange{1e-3, 1000.0, "mm",
                                                  "a micrometre inside a capillary to a metre across a body"};
inline constexpr InputRange kConvergenceMmRange{1e-3, 1e6, "mm", "the zero-parallax distance; 1 km is at infinity"};

struct StereoParams {
  double eyeSeparationMm = 2.0;  // in (0, 1000]
  double convergenceMm = 20.0;   // in (0, 1e6]
};

struct StereoPair {
  geometry::PinholeParams left, right;
};
Result<StereoPair> makeStereoPair(const geometry::PinholeParams& centre, const StereoParams& stereo);

// rgba images of the same size (4 channels, values 0..1).
Result<Image> composeStereo(const Image& left, const Image& right, StereoLayout layout);

}  // namespace af::angioscopy

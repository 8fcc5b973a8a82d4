// What angioscopy renders with when the user gives nothing: the "angioscopy" transfer-function
// preset (assets/tf/angioscopy.json: the bright lumen transparent, the wall and everything darker
// opaque, placed by the volume's automatic vessel thresholds) and settings for a fly-through:
// post-classified DVR with trilinear sampling at half the smallest voxel spacing, the adaptive
// lattice's parameters set (full resolution to 10 mm from the eye, at most 4 steps apart beyond:
// nearer, the wall of a large vessel aliases) but off (ray casting inside a vessel is faster
// uniform; slicing is faster adaptive: bench_angioscopy), depth shading
// as the depth cue over 60 mm.
#pragma once

#include <string>

#include "core/volume.h"
#include "render/volume/render_settings.h"
#include "render/volume/tf_presets.h"

namespace af::angioscopy {

inline constexpr const char* kAngioscopyPresetName = "angioscopy";

// nameOrPath empty: the angioscopy preset of this volume.
Result<render::TransferPreset> angioscopyTransferPreset(const Volume& volume, const std::string& nameOrPath = "");
render::VolumeRenderSettings angioscopySettings(const Volume& volume, const render::TransferPreset& preset);

}  // namespace af::angioscopy

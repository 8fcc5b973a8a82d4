// Scene: what the fused view shows. Layers (vessel mesh, registered soft-tissue volume,
// fluoroscopy source), the C-arm pose, the slab, the transfer function and the per-region
// fluoroscopy settings, plus change tracking so a frame redoes only what changed.
//
// JSON (paths relative to the scene file's folder; every section optional except "carm"):
//   {
//     "carm": { ...a pose, see geometry/carm_pose_json.h... },
//     "mesh": {"file": "vessels.ply", "rgb": [0.85, 0.12, 0.1], "ambient": 0.3},
//     "soft_tissue": {"file": "ct.nii.gz",
//                     "moving_from_fixed": [[..4..] x4] | "transform_file": "T.json",
//                     "transfer_function": "ct_soft_tissue" | "mr" | [{"value", "rgb", "extinction_per_mm"}...],
//                     "slab": {"center_mm": [x, y, z], "normal": [x, y, z], "thickness_mm": 20},
//                     "samples_per_voxel": 2, "cull_transparent_slices": true, "preintegrated": false},
//     "fluoro": {"file": "frames/ | frame.png | run.avi", "fps": 15},
//     "blend": {"background": {"layer_weight": 0, "fluoro_weight": 0.6, "processed": false},
//               "vessel": {...}, "slab": {...},
//               "temporal_weight": 0.5, "sharpen": 1.0, "tint": [1, 1, 1]},
//     "volume_view": {"file": "angio.nii.gz",
//                     "camera": "carm" (the scene's C-arm pose)
//                               | {"orbit": {"azimuth_deg", "elevation_deg", "roll_deg", "fov_deg",
//                                            "distance_mm", "center_mm": [x, y, z], "orthographic"}}
//                               | {"endoscope": {"eye_mm": [x, y, z], "dir": [x, y, z], "up": [x, y, z],
//                                                "fov_deg", "near_mm"}},
//                     "width": 512, "height": 512,   (orbit and endoscope; the C-arm's is its detector)
//                     "render": { ...render/volume/render_spec.h: mode, method, tf, classification, ...}}
//   }
// The volume view is the general volume renderer's view of a volume (`angiofuse render --view
// volume`): every method of render/volume selectable by the file, resolved exactly as `vr`
// resolves its options.
// Unknown keys are errors, so a misspelt setting is never silently ignored.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/fluoro_reference.h"
#include "core/input_range.h"
#include "core/math.h"
#include "core/result.h"
#include "geometry/carm_pose.h"
#include "render/slab_slices.h"
#include "render/transfer_function.h"
#include "render/volume/render_spec.h"

namespace af::scene {

// The mesh's colour a scene gives (docs/INPUT_RANGES.md: "mesh" "rgb", "ambient").
inline constexpr InputRange kMeshColourRange{0.0, 1.0, "", "a colour channel, 0 dark to 1 full"};
inline constexpr InputRange kMeshAmbientRange{0.0, 1.0, "", "the fraction of the colour lit without shading"};

struct MeshLayer {
  std::string file;
  std::array<double, 3> rgb{0.85, 0.12, 0.1};
  double ambient = 0.3;
};

struct SoftTissueLayer {
  std::string file;
  Mat4 movingFromFixed{1.0};
  // The verdict of the registration that produced movingFromFixed (a transform_file written by
  // `register`): "confirmed", the reason it is not, or "" (no verdict recorded). The fused view
  // marks a layer whose verdict is neither "" nor "confirmed" as unconfirmed.
  std::string registrationVerdict;
  bool registrationUnconfirmed() const { return !registrationVerdict.empty() && registrationVerdict != "confirmed"; }
  render::TransferFunction transferFunction = render::TransferFunction::ctSoftTissuePreset();
  render::Slab slab;
  double samplesPerVoxel = 2.0;
  bool cullTransparentSlices = true;
  bool preintegrated = false;
};

struct FluoroLayer {
  std::string file;
  double framesPerSecond = 15.0;
};

enum class ViewCamera { Carm, Orbit, Endoscope };

struct VolumeView {
  std::string file;
  ViewCamera camera = ViewCamera::Orbit;
  geometry::OrbitParams orbit;
  bool orbitCentreGiven = false;
  geometry::PinholeParams endoscope;
  render::RenderSpec render;
};

// Revision counters: each setter bumps the counter of what it changed.
struct SceneRevisions {
  uint64_t carm = 0, slab = 0, transferFunction = 0, mesh = 0, softTissue = 0, blend = 0;
  bool layersDifferFrom(const SceneRevisions& o) const {
    return carm != o.carm || slab != o.slab || transferFunction != o.transferFunction || mesh != o.mesh ||
           softTissue != o.softTissue;
  }
};

class Scene {
 public:
  std::optional<MeshLayer> mesh;
  std::optional<SoftTissueLayer> softTissue;
  std::optional<FluoroLayer> fluoro;
  std::optional<VolumeView> volumeView;
  geometry::CarmPose carm;
  std::string calibrationFile;
  FluoroBlendSettings blend = defaultBlend();

  static FluoroBlendSettings defaultBlend();

  // Mutators that keep the change tracking right.
  void setCarm(const geometry::CarmPose& pose) { carm = pose; ++revisions_.carm; }
  void setSlab(const render::Slab& slab) { softTissue->slab = slab; ++revisions_.slab; }
  void setTransferFunction(const render::TransferFunction& tf) { softTissue->transferFunction = tf; ++revisions_.transferFunction; }
  void setBlend(const FluoroBlendSettings& b) { blend = b; ++revisions_.blend; }
  void touchMesh() { ++revisions_.mesh; }
  void touchSoftTissue() { ++revisions_.softTissue; }
  const SceneRevisions& revisions() const { return revisions_; }

 private:
  SceneRevisions revisions_;
};

// Parses a scene; relative file paths resolve against baseDir. sourceName names it in messages.
Result<Scene> sceneFromJson(const nlohmann::json& json, const std::string& sourceName, const std::string& baseDir);
Result<Scene> loadScene(const std::string& path);
nlohmann::json sceneToJson(const Scene& scene);
Status saveScene(const Scene& scene, const std::string& path);

}  // namespace af::scene

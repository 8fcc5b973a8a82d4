// A complete fusion session on phantoms, shared by `angiofuse demo` and `angiofuse-trace`:
// the 3DRA-like and CT-like phantoms (CT under a known movingFromFixed), optionally the MI
// registration that recovers it, the segmented vessel mesh, a C-arm pose, a slab and transfer
// function, and the simulated fluoroscopy stream with an advancing guidewire.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>

#include "apps/session/layer_source.h"
#include "core/mesh.h"
#include "fluoro/fluoro_simulator.h"
#include "geometry/carm_pose.h"
#include "render/fusion_renderer.h"
#include "segmentation/vessel_pipeline.h"
#include "sim/phantom.h"

namespace af::vk {
class Context;
}

namespace af::app {

struct PhantomSessionOptions {
  int gridSize = 128;          // phantom size (256: the seed's 256^3 / 256 x 256 x 198)
  int detectorWidthPx = 512;
  int detectorHeightPx = 512;
  double detectorMm = 300.0;   // detector width; square pixels of pitch detectorMm / detectorWidthPx
  bool registerVolumes = false;  // run MI registration instead of using the ground truth
  int fluoroFrames = 60;
  double framesPerSecond = 15.0;
  double sweepDeg = 0.0;       // C-arm primary rotation over the first sweepFrames frames,
  int sweepFrames = 0;         // then the C-arm stays (0: the whole run)
  int64_t maxTriangles = 0;    // mesh decimation budget (0: none)
  int64_t previewTriangles = 20000;  // budget of the preview mesh drawn while moving (0: none)
};

struct PhantomSession {
  sim::Phantom angio, ct;
  Volume ctInFixedWorld;       // the CT with worldFromVoxel = fixedFromVoxel (for the DRR)
  Mat4 trueMovingFromFixed{1.0};
  Mat4 movingFromFixed{1.0};   // what the renderer uses (registered or true)
  nlohmann::json registration; // registration report when it ran
  bool registrationUnconfirmed = false;  // its verdict was not "confirmed": frames get marked
  seg::VesselSegmentation vessels;
  Mesh previewMesh;            // decimated copy for moving frames (the full mesh when small enough)
  geometry::CarmPose pose;
  render::Slab slab;
  render::TransferFunction transferFunction = render::TransferFunction::ctSoftTissuePreset();
  std::unique_ptr<fluoro::FluoroSimulator> fluoro;
  nlohmann::json timingsMs = nlohmann::json::object();

  render::SoftTissueLayer softTissueLayer() const;
  // A copy of the 3-D layers for a live session (MemoryLayerSource), or, with withData false,
  // only their settings (registration, transfer function, sampling) for a FileLayerSource.
  std::shared_ptr<SessionLayers> liveLayers(bool withData = true) const;
};

// The CT placement of the session: 6 degrees about an oblique axis and (8, -5, 4) mm.
Mat4 sessionMovingFromFixed();

Result<std::unique_ptr<PhantomSession>> buildPhantomSession(const vk::Context& ctx, const PhantomSessionOptions& options);

}  // namespace af::app

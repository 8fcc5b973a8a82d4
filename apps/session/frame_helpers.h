// Frame helpers shared by the trace tool, its soak and the viewer: the session's renderers and
// fluoroscopy frames, reduced-resolution moving frames, the C-arm geometry at a resolution
// divisor, the process's resident memory, and the testing-only fault injection options.
#pragma once

#include "core/fluoro_reference.h"
#include "core/image.h"
#include "geometry/carm_geometry.h"
#include "render/fusion_renderer.h"

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

namespace af::vk {
class Context;
}

namespace af::app {

struct PhantomSession;

// A renderer with both layers at 1/factor of the detector: `mesh` and the layer's own sampling
// for factor 1, else `previewMesh` and movingSamplesPerVoxel (preview quality).
Result<std::unique_ptr<render::FusionRenderer>> makeLayerRenderer(const vk::Context& ctx, const Mesh& mesh,
                                                                  const Mesh& previewMesh, render::SoftTissueLayer layer,
                                                                  int width, int height, int factor,
                                                                  double movingSamplesPerVoxel);
// The same for the phantom session (its vessel mesh, preview mesh and slab layer).
Result<std::unique_ptr<render::FusionRenderer>> makeSessionRenderer(const vk::Context& ctx, const PhantomSession& s,
                                                                    int width, int height, int factor,
                                                                    double movingSamplesPerVoxel);
// The first `count` frames of the session's simulated fluoroscopy (streams loop over them).
Result<std::vector<Image>> simulateFluoroFrames(PhantomSession& s, int count);

// --inject-fault-after N / --inject-fault KIND (testing): the N-th Vulkan call of the faulted
// frame fails with KIND. With liveKinds (the trace tool's live run and the viewer,
// apps/session/live_faults.h) the option takes a comma-separated list of every kind a running
// session survives, layer failures included; the program injects them.
struct FaultInjectionOptions {
  int after = 0;
  std::vector<std::string> kinds{"device_lost"};
  void addTo(CLI::App& app, const std::string& fromWhen, bool liveKinds = false);
};

// Frame-time statistics (nearest rank; p50 of an even count is the upper middle value).
struct Percentiles {
  double p50 = 0, p95 = 0, p99 = 0, max = 0;
  int count = 0;
};
Percentiles percentiles(std::vector<double> values);

// Resident set size in MiB (Linux /proc), for the flat-memory checks; -1 when unreadable.
double residentMiB();

// The pose's geometry with the detector at 1/factor of its pixels (same field of view), through
// the calibration table when there is one.
geometry::CarmGeometry geometryFor(const geometry::CarmPose& pose, int factor,
                                   const geometry::CalibrationTable* calibration = nullptr);

// Renders the moving frame at 1/factor resolution and brings it back to the detector grid.
Result<render::FusionFrame> renderReduced(render::FusionRenderer& reduced, const geometry::CarmPose& pose, int factor,
                                          const Image& fluoroFull, const FluoroBlendSettings& blend, int width, int height,
                                          const geometry::CalibrationTable* calibration = nullptr);

// The fused view's mark of a registration that is not confirmed (registration/verdict.h): a
// border of amber and black stripes, min(w, h) / 40 pixels wide (at least 4), drawn over the
// frame's edge, where it covers no anatomy at the centre and cannot be taken for an image
// feature. Every program that shows the fused view applies it (render, trace, viewer).
void markUnconfirmedRegistration(Image& rgb);
// The same on RGBA8 bytes (amber 255, 179, 0: 0.7 rounded as the float frame's upload rounds it).
void markUnconfirmedRegistration(std::vector<uint8_t>& rgba8, int width, int height);
// RGBA8 bytes (rows top down) as a 3-channel float image in [0, 1].
Image imageOfRgba8(const std::vector<uint8_t>& rgba8, int width, int height);

}  // namespace af::app

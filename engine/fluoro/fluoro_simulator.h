// FluoroSimulator: a simulated fluoroscopy stream served through af::FrameSource, so the fusion
// renderer cannot tell it from a file sequence or a frame grabber.
//
// Per frame (index i, time t = i / fps):
//   geometry = C-arm pose of frame i (+ calibration)      -> the C-arm may move between frames
//   depth    = GPU DRR line integrals of the volume (render/drr_geometry.h, render/drr_renderer.h)
//            + the guidewire's analytic optical depth (guidewire_projection.h), its tip at
//              arc length min(L, start + speed * t) along the vessel path
//   counts   = Poisson(N0 exp(-depth)), seeded per (seed, i)       (quantum_noise.h)
//   image    = windowed log transform, bright = less attenuation   (FluoroFrame::image)
// Frames are a pure function of (volume, options, i): simulate(i) may be called in any order and
// repeats bit for bit, and next() walks i = 0, 1, ... frameCount - 1.
#pragma once

#include <functional>
#include <memory>
#include <optional>

#include "core/frame_source.h"
#include "core/perspective_projection.h"
#include "fluoro/guidewire_path.h"
#include "fluoro/guidewire_projection.h"
#include "fluoro/quantum_noise.h"
#include "geometry/calibration.h"
#include "geometry/carm_geometry.h"
#include "render/drr_renderer.h"
#include "vk/volume_texture.h"

namespace af::fluoro {

// The C-arm pose of a frame; must be valid (validateCarmPose) for every index the stream uses.
using PoseAtFrame = std::function<geometry::CarmPose(int frameIndex)>;
PoseAtFrame fixedPose(const geometry::CarmPose& pose);
// Primary angle swept linearly by sweepDeg over frames 0 .. frameCount - 1 (wrapped to
// [-180, 180]), everything else fixed: a rotational run or a repositioning of the C-arm.
PoseAtFrame primarySweep(const geometry::CarmPose& start, double sweepDeg, int frameCount);

// The patient after a rigid motion (a point at X is now at motion * X): the volume re-placed
// and the wire's path moved with the vessels, for simulating frames of a patient who moved after
// the registration (motion/motion_check.h is tested on them).
struct MovedPatient {
  Volume volume;
  GuidewirePath path;
};
MovedPatient movePatient(const Volume& volume, const GuidewirePath& path, const Mat4& motion);

struct FluoroSimulatorOptions {
  int frameCount = 30;
  double framesPerSecond = 15.0;  // pulsed fluoroscopy runs at 7.5, 15 or 30
  double stepMm = 1.0;            // DRR sample spacing (bench_drr: error against run time)
  AttenuationMap attenuation = AttenuationMap::fromHounsfield();
  double photonsPerPixel = 5000.0;  // N0: unattenuated quanta per pixel
  bool quantumNoise = true;
  uint64_t seed = 1;
  bool withGuidewire = true;
  GuidewireSpec wire;
  double wireStartMm = 40.0;       // inserted length at frame 0 (from the path's root)
  double wireSpeedMmPerS = 15.0;   // tip advance; the tip stops at the path's end
  int wireSamplesPerAxis = 3;
  std::optional<DisplayWindow> display;  // empty: from frame 0's noise-free depth
};

// Valid ranges (docs/INPUT_RANGES.md); `fluoro` checks its options against the same definitions.
inline constexpr InputRange kFluoroFrameCountRange{1.0, 1e6, "frames", "over 9 hours at 30 frames/s", true};
inline constexpr InputRange kWireSpeedMmPerSRange{0.0, 1000.0, "mm/s", "a guidewire advances at about 1..50 mm/s"};
inline constexpr InputRange kWireStartFractionRange{0.0, 1.0, "", "a fraction of the vessel route"};
inline constexpr InputRange kSweepPrimaryDegRange{-720.0, 720.0, "deg",
                                                  "two turns; a rotational run turns about 200 deg"};

Status validateFluoroSimulatorOptions(const FluoroSimulatorOptions& options);

struct SimulatedFrame {
  FluoroFrame frame;       // display image in [0, 1]
  Image tissueDepth;       // DRR of the volume alone
  Image wireDepth;         // guidewire only (zero where the wire is not)
  Image counts;            // quanta per pixel (noisy when quantumNoise)
  geometry::CarmGeometry geometry;
  double insertedMm = 0.0;  // wire length along the path
  Vec3 tipWorldMm{0.0};
  Vec2 tipPx{0.0};
  double drrGpuMs = 0.0, drrTotalMs = 0.0, frameMs = 0.0;
};

class FluoroSimulator final : public FrameSource {
 public:
  // Uploads the volume once. The path is in the volume's world (see transformPath for a CT
  // placed under movingFromFixed). The context must outlive the simulator.
  static Result<std::unique_ptr<FluoroSimulator>> create(const vk::Context& ctx, const Volume& volume,
                                                         GuidewirePath path, PoseAtFrame poses,
                                                         std::optional<geometry::CalibrationTable> calibration,
                                                         const FluoroSimulatorOptions& options);

  Result<SimulatedFrame> simulate(int frameIndex) const;
  // Inserted wire length at a frame: monotone non-decreasing in the index.
  double insertedLengthMm(int frameIndex) const;
  const DisplayWindow& displayWindow() const { return window_; }
  const GuidewirePath& path() const { return path_; }
  const FluoroSimulatorOptions& options() const { return options_; }

  Result<std::optional<FluoroFrame>> next() override;
  double framesPerSecond() const override { return options_.framesPerSecond; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::string describe() const override;

 private:
  FluoroSimulator() = default;
  Result<geometry::CarmGeometry> geometryAt(int frameIndex) const;

  const vk::Context* ctx_ = nullptr;
  std::optional<render::DrrRenderer> drr_;
  std::optional<vk::VolumeTexture> texture_;
  Mat4 voxelFromWorld_{1.0};
  GuidewirePath path_;
  PoseAtFrame poses_;
  std::optional<geometry::CalibrationTable> calibration_;
  FluoroSimulatorOptions options_;
  DisplayWindow window_;
  int width_ = 0, height_ = 0;
  int nextIndex_ = 0;
};

}  // namespace af::fluoro

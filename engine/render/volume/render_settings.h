// What a volume rendering computes, shared by the GPU ray caster (shaders/volume/*.glsl), the
// texture slicer and the CPU reference in double (render/reference/reference_ray_caster.h).
// The definitions below are the contract all three implement; the reference is the ground
// truth of every error figure.
//
// Rays. A camera (geometry/camera.h) gives each pixel centre a ray o + t d, d unit, t in mm,
// starting at the camera's near distance. The ray is clipped to the grid's outer faces (voxel
// coordinates [-1/2, n - 1/2] on each axis), to every clip half-space n . x <= c (world) and to
// t >= nearMm, giving [tEnter, tExit]; no interval means the ray misses (background, no work).
// Samples lie at t_k = k h for every integer k with tEnter <= t_k <= tExit (h = stepMm): the
// lattice is anchored at the ray's origin, so moving a clip plane or skipping empty space never
// shifts the samples that remain. With adaptive sampling t_k is the adaptive lattice of
// render/volume/ray_lattice.h and every h below is sample k's thickness t_k+1 - t_k.
//
// Values. v_k is the physical value (rescale applied) at voxel coordinate p(t_k) by the chosen
// interpolation, with clamp-to-edge addressing (beyond the outer voxel centres the edge value):
//   nearest  the voxel at floor(p + 1/2) per axis;
//   linear   trilinear (core/sampling.h);
//   cubic    the uniform cubic B-spline (approximating, C2) over the 4 x 4 x 4 neighbours.
// Gradients (shading, 2-D transfer functions) are of that interpolated field in world units:
// central differences at +-1 voxel along each voxel axis, or the 3 x 3 x 3 Sobel operator on
// voxel-spaced samples, mapped to world by the transpose of voxelFromWorld's linear part.
//
// Modes.
//   Dvr         emission-absorption front to back: alpha_k = 1 - exp(-tau_k h) (evaluated without
//               cancellation), C += T alpha_k rgb_k, T *= 1 - alpha_k; stops when T falls below
//               earlyTerminationTransmittance (0: never). Output rgb = C + T background,
//               alpha = 1 - T. Classification:
//                 post            tau, rgb of the transfer function at v_k (and |gradient| for a
//                                 2-D function: tau times the gradient factor, then the
//                                 widgets' medium at (v_k, |gradient|) added, tau = tau_1 +
//                                 tau_w, tau rgb = tau_1 rgb_1 + (tau rgb)_w; the reference
//                                 evaluates the widgets exactly, the GPU through their 512 x 256
//                                 table, render/transfer_widgets.h);
//                 pre             the transfer function applied to the voxels first, as
//                                 (tau rgb, tau), and that field interpolated (nearest or
//                                 linear): tau_k, rgb_k = (tau rgb)_k / tau_k; shading uses the
//                                 gradient of the scalar field. The GPU stores the classified
//                                 voxels as 16-bit floats (3 significant digits);
//                 preintegrated   the segment from t_k-1 (front) to t_k (back), the value linear
//                                 from v_k-1 to v_k, contributes the emission-absorption integral
//                                 over it, shaded with the gradient and depth at t_k. The reference
//                                 integrates exactly; the GPU looks it up in a 256 x 256 table
//                                 (render/preintegration.h) built on the GPU from the 4096-entry
//                                 table whenever the function or the step changes.
//   Mip, MinIp  the largest / smallest v_k.
//   XrayAverage the mean of v_k.
//   XraySum     the optical depth sum_k max(0, muPerValue v_k + muOffset) h.
//   Cvp         closest-vessel projection: v_k of the first k with v_k >= cvpThreshold and
//               v_k >= v_k+1 (the first local maximum above the threshold; the last sample
//               counts as one); the largest v_k when there is none.
//   Iso         the first k with v_k >= isoValue; when k is not the first sample, the crossing is
//               refined by bisectionSteps bisections of [t_k-1, t_k] on the interpolated field,
//               then the secant through the bracket's ends (the reference also converges fully);
//               the hit is shaded (Blinn-Phong, headlight) in surfaceRgb with alpha 1. Rays without
//               a hit show the background with alpha 0. With isoRefineStepMm = r > 0 the
//               ray's entry tEnter and exit tExit join the samples as points of their own (a
//               ray with no lattice sample stays a miss): the first point at or above the iso
//               value is the hit (at tEnter itself when that is the first), and before it each
//               interval [a, b] between consecutive points, both below the iso value, is searched
//               by halving, front to back: an interval longer than max(r, (b - a) / 65536) is
//               split at its midpoint m; if v(m) reaches the iso value, [a, m] is the bracket
//               that is bisected, else [a, m] is searched, then [m, b]. So a surface the lattice
//               steps over (a vessel thinner than h, or one just inside a face) is found where r
//               resolves it. The GPU drops every part its bounds rule out (empty_space_grid.h,
//               recordSurfaceBound: the largest value near the part, and for linear
//               interpolation how fast the field can rise there), which finds the same bracket;
//               the reference searches them all.
// Scalar modes (all but Dvr and Iso) output the value in alpha and a grey
// g = clamp((value - windowLow) / (windowHigh - windowLow), 0, 1) in rgb (XraySum inverted:
// bright = little attenuation, as on a fluoroscopy monitor); rays that miss give g = 0 and
// alpha = missValue.
//
// Shading (Dvr with shading on, and Iso): headlight l = -d, h = l; n = -gradient / |gradient|;
// rgb' = rgb (ambient + diffuse |n . l|) + specular |n . h|^shininess; samples whose gradient is
// below minGradient per mm keep rgb unshaded. Depth shading (both modes, and any strength in
// [0, 1]): rgb' *= 1 - depthShading clamp((t - depthNearMm) / (depthFarMm - depthNearMm), 0, 1).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/perspective_projection.h"
#include "render/slab_slices.h"
#include "render/transfer_function.h"
#include "render/transfer_widgets.h"
#include "render/volume/ray_lattice.h"

namespace af::render {

enum class CompositeMode { Dvr, Mip, MinIp, XrayAverage, XraySum, Cvp, Iso };
enum class Classification { Pre, Post, Preintegrated };
enum class Interpolation { Nearest, Linear, Cubic };
enum class GradientOperator { CentralDifference, Sobel };
// How the Dvr integral is evaluated: ray casting front to back (every mode), or view-aligned
// texture slicing back to front (Dvr, post- or pre-integrated classification; the slices are
// planes at depths k h from the camera's view point, drawn over the whole view).
enum class RenderMethod { RayCast, Slicing };

const char* compositeModeName(CompositeMode mode);  // "dvr", "mip", "minip", "xray", "xraysum", "cvp", "iso"
Result<CompositeMode> compositeModeFromName(const std::string& name);
const char* classificationName(Classification c);   // "pre", "post", "preintegrated"
Result<Classification> classificationFromName(const std::string& name);
const char* interpolationName(Interpolation i);     // "nearest", "linear", "cubic"
Result<Interpolation> interpolationFromName(const std::string& name);

// Gradient-magnitude modulation of the extinction: tau(v, g) = tau(v) factor(|g|), factor
// linear between points (gradient per mm increasing) and constant beyond the ends. Together with
// the 1-D function it is a 2-D transfer function (value x gradient magnitude) of the sample and
// its gradient, so it goes with post-classification only (validateRenderSettings says so).
struct GradientOpacityPoint {
  double gradientPerMm = 0.0;  // physical units per mm
  double factor = 1.0;         // >= 0
};

struct ShadingParams {
  double ambient = 0.3, diffuse = 0.7, specular = 0.2, shininess = 24.0;
  double minGradientPerMm = 1e-6;
};

struct VolumeRenderSettings {
  CompositeMode mode = CompositeMode::Dvr;
  RenderMethod method = RenderMethod::RayCast;
  Classification classification = Classification::Post;
  Interpolation interpolation = Interpolation::Linear;
  GradientOperator gradient = GradientOperator::CentralDifference;
  double stepMm = 0.5;
  // Spacing growing with the distance from the eye (render/volume/ray_lattice.h); perspective
  // cameras only. Off: the uniform lattice t_k = k stepMm.
  AdaptiveSampling adaptive;

  // Dvr
  TransferFunction transferFunction = TransferFunction::ctSoftTissuePreset();
  std::vector<GradientOpacityPoint> gradientOpacity;  // empty: no gradient factor
  TransferWidgets widgets;                            // empty: no 2-D widgets
  double earlyTerminationTransmittance = 1.0 / 1024.0;
  bool shading = false;
  ShadingParams shade;
  double depthShading = 0.0;               // 0: off
  double depthNearMm = 0.0, depthFarMm = 1.0;

  // Scalar modes
  double windowLow = 0.0, windowHigh = 1.0;
  double missValue = 0.0;
  double cvpThreshold = 0.0;
  AttenuationMap attenuation;               // XraySum

  // Iso
  double isoValue = 0.0;
  std::array<double, 3> surfaceRgb{0.93, 0.86, 0.75};
  int bisectionSteps = 6;                   // the reference refines to convergence
  double isoRefineStepMm = 0.0;             // sub-step between samples (mm); 0: off

  std::vector<HalfSpace> clipPlanes;        // world n . x <= c
  std::array<double, 3> background{0.0, 0.0, 0.0};
  // Empty-space skipping and, for Mip/MinIp, the skipping of bricks that cannot change the
  // ray's result. Exact for the samples it keeps (they sit on the same lattice).
  bool emptySpaceSkipping = true;
  // Mip, MinIp and Cvp with skipping on: let the renderer turn the result bound off where it does
  // not pay. Whether it pays depends on the data and the device: on lavapipe a vector of 8 rays
  // waits for its busiest lane, so the per-brick test costs about what the skipped bricks save
  // (avm_angio, 83 % of the samples skipped: no faster) or more (the seed phantom's noisy head,
  // 26 % skipped: 1.4x slower). So it is measured: one frame with the bound, the next without, and
  // the next kResultBoundHoldFrames frames of that mode use the bound only if its frame took less
  // than kResultBoundKeepRatio of the other's GPU time; then it probes again. The image is the
  // same either way (skipping is exact); VolumeRenderStats says when the bound was off.
  bool adaptiveResultBound = false;
};

inline constexpr double kIsoSearchSplit = 65536.0;    // the iso search's intervals: at least h / this
inline constexpr double kResultBoundKeepRatio = 0.95;  // the bound must save 5 % to be kept
inline constexpr int kResultBoundHoldFrames = 30;      // a second at 30 frames/s

// Ranges: step in [1e-3, 100] mm, window low < high (finite), termination in [0, 1), bisection
// steps in [0, 40], depth shading in [0, 1], gradient opacity points valid and increasing.
// Valid ranges (docs/INPUT_RANGES.md) of the settings the `vr` options and a scene's
// volume_view.render keys give (step_mm, early_termination, depth_shading).
inline constexpr InputRange kRayStepMmRange{1e-3, 100.0, "mm",
                                            "a micrometre is far finer than any voxel; 100 mm skips whole heads"};
inline constexpr InputRange kEarlyTerminationRange{0.0, 0.5, "",
                                                   "a transmittance: beyond 0.5 rays stop while half the light still passes"};
inline constexpr InputRange kIsoRefineStepMmRange{0.0, 10.0, "mm",
                                                  "0 turns the search between samples off; 10 mm finds nothing a step would miss"};
inline constexpr InputRange kDepthShadingRange{0.0, 1.0, "", "a fraction of the brightness"};
Status validateRenderSettings(const VolumeRenderSettings& settings);

// factor(|g|) of the gradient opacity points (1 when there are none).
double gradientOpacityFactor(const std::vector<GradientOpacityPoint>& points, double gradientPerMm);

}  // namespace af::render

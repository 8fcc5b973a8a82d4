#include "core/timing.h"
#include "segmentation/vessel_pipeline.h"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "segmentation/marching_cubes.h"
#include "segmentation/mesh_decimation.h"
#include "segmentation/mesh_smoothing.h"

namespace af::seg {

namespace {

using Clock = std::chrono::steady_clock;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

Result<VesselSegmentation> segmentVessels(const Volume& volume, const VesselSegmentationOptions& o) {
  const auto start = Clock::now();
  if (volume.voxelCount() <= 0 || volume.bytes().size() != size_t(volume.voxelCount()) * volume.voxelSize())
    return makeError(ErrorCode::InvalidArgument, "segmentation: the volume is empty");
  AF_TRY(checkRange(double(o.minComponentVoxels), kMinComponentVoxelsRange, "segmentation: --min-component"));
  AF_TRY(checkRange(o.smoothIterations, kSmoothIterationsRange, "segmentation: --smooth"));
  AF_TRY(checkRange(double(o.maxTriangles), kMaxTrianglesRange, "segmentation: --max-triangles"));
  // NaN voxels slip through every threshold comparison and reached the mesh as NaN vertices,
  // reported at the output file; refuse them here, as render, drr and register do.
  if (volume.hasNonFinite()) {
    const float* v = volume.data<float>();
    int64_t first = 0, count = 0;
    for (int64_t i = volume.voxelCount() - 1; i >= 0; --i)
      if (!std::isfinite(v[i])) first = i, ++count;
    const Dims3& d = volume.dims();
    return makeError(ErrorCode::InvalidArgument,
                     "the volume holds " + std::to_string(count) + " NaN or infinite voxels (the first at voxel (" +
                         std::to_string(first % d.x) + ", " + std::to_string(first / d.x % d.y) + ", " +
                         std::to_string(first / (int64_t(d.x) * d.y)) + ")); segmentation needs finite values");
  }
  VesselSegmentation r;
  auto t = Clock::now();
  if (!o.lower || !o.upper) {
    ThresholdOptions to = o.thresholds;
    to.threads = o.threads;
    AF_ASSIGN(r.automatic, automaticThresholds(volume, to));
  }
  r.automaticLower = !o.lower;
  r.automaticUpper = !o.upper;
  r.lower = o.lower ? *o.lower : r.automatic->lower;
  r.upper = o.upper ? *o.upper : r.automatic->upper;
  AF_TRY(validateThresholds(r.lower, r.upper));
  r.thresholdsMs = millisecondsSince(t);

  t = Clock::now();
  HysteresisOptions ho;
  ho.lower = r.lower;
  ho.upper = r.upper;
  ho.connectivity = o.connectivity;
  ho.minComponentVoxels = o.minComponentVoxels;
  ho.threads = o.threads;
  AF_ASSIGN(r.hysteresis, hysteresisSegment(volume, ho));
  r.hysteresisMs = millisecondsSince(t);
  if (r.hysteresis.seedVoxels == 0) {
    const ValueRange range = volume.valueRange();
    return makeError(ErrorCode::InvalidArgument, "segmentation: no voxel reaches the upper threshold " + num(r.upper) +
                                                     " (values " + num(range.min) + " to " + num(range.max) +
                                                     "): no vessels");
  }
  if (r.hysteresis.vesselVoxels == 0)
    return makeError(ErrorCode::InvalidArgument, "segmentation: every vessel component is smaller than " +
                                                     std::to_string(o.minComponentVoxels) + " voxels");

  bool growMask = false;
  if (o.halfMaximumWall && r.automatic) {
    t = Clock::now();
    HalfMaximumOptions hm = o.halfMaximum;
    hm.threads = o.threads;
    const double bg = r.automatic->backgroundValue, lumen = r.automatic->vesselValue;
    // Background voxels: below a quarter of the contrast, or up to the end of a tissue class
    // (bone) when the histogram has one, so that bone is the background beside it. Not the
    // selection threshold: the estimate would then depend on it, and at half contrast it takes
    // in the partial-volume edges.
    double cutoff = bg + 0.25 * (lumen - bg);
    if (r.automatic->tissueModeFound) cutoff = std::max(cutoff, r.automatic->tissueEnd + r.automatic->noiseSigma);
    AF_ASSIGN(const LocalBackground background, estimateLocalBackground(volume, cutoff, bg, hm));
    // A background uniform to 2 % of the contrast (air around the vessels, as in most 3DRA):
    // the field is the volume rescaled, and where the selection threshold is not above the
    // wall level the labels hold every wall voxel, so they need not grow.
    const bool uniform = backgroundIsUniform(background, bg, 0.02 * (lumen - bg));
    if (uniform) {
      AF_ASSIGN(r.wallField, uniformHalfMaximumField(volume, bg, lumen));
    } else {
      AF_ASSIGN(r.wallField, halfMaximumField(volume, background, lumen, o.threads));
    }
    growMask = !uniform || r.lower > bg + kHalfMaximumLevel * (lumen - bg);
    r.uniformBackground = uniform;
    r.wallAtHalfMaximum = true;
    r.backgroundMs = millisecondsSince(t);
  }
  if (o.buildMesh) {
    t = Clock::now();
    IsoSurfaceOptions mo;
    mo.threads = o.threads;
    mo.computeNormals = o.computeNormals;
    mo.mask = &r.hysteresis.labels;
    if (r.wallAtHalfMaximum) {
      Volume grown;
      if (growMask) {
        AF_ASSIGN(grown, dilateLabels(r.hysteresis.labels, o.threads));
        mo.mask = &grown;
      }
      AF_ASSIGN(r.mesh, extractIsoSurface(r.wallField, kHalfMaximumLevel, mo));
    } else {
      AF_ASSIGN(r.mesh, extractIsoSurface(volume, r.lower, mo));
    }
    r.meshMs = millisecondsSince(t);
    if (o.smoothIterations > 0) {
      t = Clock::now();
      TaubinOptions so;
      so.iterations = o.smoothIterations;
      so.threads = o.threads;
      AF_TRY(taubinSmooth(r.mesh, so));
      r.smoothMs = millisecondsSince(t);
    }
    if (o.maxTriangles > 0) {
      t = Clock::now();
      DecimationOptions d;
      d.maxTriangles = o.maxTriangles;
      AF_TRY(decimateToBudget(r.mesh, d));
      r.decimateMs = millisecondsSince(t);
    }
  }
  r.totalMs = millisecondsSince(start);
  return r;
}

}  // namespace af::seg

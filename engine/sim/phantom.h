// Seeded, deterministic phantom volumes of one shared analytic head (engine/sim/anatomy.h):
// a 3DRA-like angiography volume with its ground-truth vessel mask and centrelines, and CT-like
// and MR-like head volumes that can be placed under a known rigid movingFromFixed.
//
// Placement. The anatomy is defined in the fixed (3DRA) world. A phantom's own world (the
// "moving" world for ct/mr) is the fixed world moved by movingFromFixed, and its grid is
// axis-aligned in that world, centred on originOffsetMm:
//   movingWorldFromVoxel = translate(originOffsetMm - spacing * (dims - 1) / 2) * scale(spacing)
//   voxel v shows the anatomy at fixedFromMoving * movingWorldFromVoxel * v.
// The two knobs are independent: movingFromFixed moves the anatomy in the moving world,
// originOffsetMm moves only the grid (the header origin). A CT whose header origin is far from
// the 3DRA's but that still shows the head: movingFromFixed = translate(o) * R and
// originOffsetMm = o; registration must then recover the large translation o.
//
// Determinism: the output bytes depend only on the options (not on the thread count): noise is
// a pure function of (seed, kind, linear voxel index) and the anatomy of anatomySeed.
#pragma once

#include <cstdint>

#include "core/result.h"
#include "core/volume.h"
#include "sim/anatomy.h"
#include "sim/modality.h"

namespace af::sim {

struct PhantomOptions {
  PhantomKind kind = PhantomKind::Angio;
  int size = 0;               // largest dimension, 16..1024; 0 = the seed's 256 (phantomGrid)
  uint64_t seed = 1;          // noise
  uint64_t anatomySeed = 1;   // vessel tree layout; use the same value for a 3DRA and its CT/MR
  bool withNoise = true;
  double noiseSigma = -1.0;   // physical units (HU for ct); < 0: the kind's default (40, 6, 12)
  double biasFieldFraction = 0.0;  // smooth multiplicative field 1 +- this, 0..0.5 (MR-like)
  bool antiAlias = true;      // partial-volume soft edges; false: hard tissue values
  Mat4 movingFromFixed = Mat4(1.0);  // rigid (proper rotation + translation)
  Vec3 originOffsetMm{0.0};   // grid centre in the phantom's own world
  int threads = 0;            // 0: std::thread::hardware_concurrency()
};

struct Phantom {
  PhantomKind kind = PhantomKind::Angio;
  // angio: uint16, 3DRA units; ct: int16, HU = stored - 1024 (rescale intercept -1024);
  // mr: uint16, T1-like units. worldFromVoxel is movingWorldFromVoxel above.
  Volume volume;
  // angio only (else empty): uint8 VesselLabel on volume's grid, non-zero where the voxel centre
  // is inside a vessel tube, the aneurysm or a nidus vessel.
  Volume vesselMask;
  Anatomy anatomy;            // ground truth in the fixed world: head, centrelines, aneurysm, nidus
  Mat4 movingFromFixed = Mat4(1.0);  // as requested: the registration ground truth
  Mat4 fixedFromVoxel = Mat4(1.0);   // fixedFromMoving * volume.worldFromVoxel()
  double noiseSigma = 0.0;    // effective (0 without noise)
  int threadsUsed = 1;
  double generationSeconds = 0.0;
};

// Checks every option; messages name the option and the accepted range.
Status validatePhantomOptions(const PhantomOptions& options);

// The grid placement rule above (axis-aligned, centred on originOffsetMm).
Mat4 phantomWorldFromVoxel(const PhantomGrid& grid, const Vec3& originOffsetMm);

// Generates the volume (and mask). About a second for the 256^3 angio on two cores.
Result<Phantom> generatePhantom(const PhantomOptions& options);

// Ground-truth tissue shown at a (continuous) voxel coordinate of ph.volume.
Tissue tissueAtVoxel(const Phantom& ph, const Vec3& voxel);

// The smooth bias field at a voxel, 1 + fraction * g with |g| <= 1 (a low-order polynomial of
// the voxel position normalised to [-1, 1] per axis): a scanner-frame property, so it follows
// the grid, not the anatomy.
double biasFieldAt(const Dims3& dims, const Vec3& voxel, double fraction);

}  // namespace af::sim

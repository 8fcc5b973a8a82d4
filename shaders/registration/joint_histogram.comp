#version 460
// Joint histogram of (fixed bin, moving intensity) over a lattice of fixed voxels, the moving
// volume resampled trilinearly (hardware linear filter, clamp to edge) under a rigid transform.
//
// Binning (engine/registration/joint_histogram.h has the full argument): fixed bins are
// precomputed on the CPU once per level (the fixed volume is never resampled) and read packed
// 4 per uint; the moving intensity t (in bin units) is spread linearly over bins floor(t) and
// floor(t) + 1 with integer weights weightOne - w1 and w1. Integer sums make the result
// independent of scheduling: bit-identical on every run.
//
// Speed on lavapipe (a workgroup runs as coroutines on one CPU thread, shared atomics are
// scalar locked instructions): each sample costs two shared atomics, its cell's count and its
// cell's upper-bin weight sum, from which the host rebuilds both bins:
//   h[f][m] = weightOne * count[f][m] - w1sum[f][m] + w1sum[f][m - 1].
// Weights have 16 fractional bits (weightOne = 65536): coarser weights (8 bits, one packed
// atomic per sample before) made MI a staircase in the transform whose steps stopped the
// optimiser 0.01-0.03 mm from a volume's registration with itself. The two 64 x 64 uint arrays
// fill 32 KiB, so the outside count goes to the slab by one global atomic per invocation.
// A workgroup takes runs of 63 consecutive samples per invocation (x fastest: neighbouring
// lanes read nearby texels) and after 16 runs (64,512 samples, so no sum can overflow) adds
// the cells into its own slab of the output buffer with plain loads and stores (the slab
// belongs to this workgroup alone: no global atomics on cells, no cache-line ping-pong between
// threads); the upper-weight sums are 64-bit there (two words with a carry). The host sums the slabs.
#extension GL_GOOGLE_include_directive : require
#include "shared/registration.h"

layout(local_size_x = AF_REGISTRATION_GROUP_SIZE) in;
layout(constant_id = 0) const uint kBins = 64;
// A masked level (sample_lattice.h, MetricLevel::sampledPoints): the samples are the lattice
// points listed in SampledPoints, not the whole lattice, and p.totalSamples counts the list.
layout(constant_id = 1) const bool kCompacted = false;

layout(binding = 0) uniform sampler3D movingTex;
layout(binding = 1, std430) readonly buffer FixedBins { uint fixedBins[]; };
// Per workgroup: [outside, 0, 0, 0, (count, w1sum low, w1sum high) per cell].
layout(binding = 2, std430) buffer Slabs { uint slabs[]; };
// Lattice index (x fastest) of each sample, ascending; one unused word when not compacted.
layout(binding = 3, std430) readonly buffer SampledPoints { uint sampledPoints[]; };
layout(push_constant) uniform Push { RegistrationHistogramPush p; };

shared uint localCount[kBins * kBins];
shared uint localUpper[kBins * kBins];

const uint kCells = kBins * kBins;
const uint kPerInvocation = AF_REGISTRATION_SAMPLES_PER_INVOCATION;
const uint kRun = AF_REGISTRATION_SAMPLES_PER_INVOCATION * AF_REGISTRATION_GROUP_SIZE;
const uint kFlush = AF_REGISTRATION_FLUSH_SAMPLES;

// Adds lattice point ijk (lattice index `index`, x fastest) to the shared histogram. cellTc is the
// moving texture coordinate of the point's cell corner (voxel ijk * stride).
void sampleAt(vec3 cellTc, ivec3 ijk, uint index, inout uint outsideHere) {
  const vec3 r0 = p.textureFromFixedVoxelRow0.xyz, r1 = p.textureFromFixedVoxelRow1.xyz,
             r2 = p.textureFromFixedVoxelRow2.xyz;
  const ivec3 fixedMax = ivec3(p.fixedMaxX, p.fixedMaxY, p.fixedMaxZ);
  const int s = p.strideVoxels;
  const uint us = uint(s);
  // Jittered voxel inside the cell and its sub-voxel offset, clamped to the grid (the same rule
  // as SampleLattice::fixedPoint).
  const ivec3 v0 = ijk * s;
  ivec3 voxel = v0;
  if (s > 1) {
    const uint h = registrationJitterHash(index ^ p.jitterSeed);
    voxel = min(v0 + ivec3(h % us, (h / us) % us, (h / (us * us)) % us), fixedMax);
  }
  const vec3 point = clamp(vec3(voxel) + registrationSubvoxelOffset(index ^ p.jitterSeed), vec3(0.0), vec3(fixedMax));
  const vec3 jitter = point - vec3(v0);
  const vec3 tc = cellTc + (jitter.x * vec3(r0.x, r1.x, r2.x) + jitter.y * vec3(r0.y, r1.y, r2.y) +
                           jitter.z * vec3(r0.z, r1.z, r2.z));
  // A fixed bin >= kBins marks a point outside the fixed mask (sample_lattice.h): skipped.
  const uint fixedBin = (fixedBins[index >> 2u] >> ((index & 3u) * 8u)) & 0xffu;
  const bool inside = all(greaterThanEqual(tc, vec3(0.0))) && all(lessThanEqual(tc, vec3(1.0)));
  if (fixedBin >= kBins) {
  } else if (inside) {
    const float t = clamp(textureLod(movingTex, tc, 0.0).r * p.binScale + p.binOffset, 0.0, float(kBins - 1u));
    const uint b0 = min(uint(t), kBins - 2u);
    const uint w1 = uint((t - float(b0)) * float(p.weightOne) + 0.5);
    atomicAdd(localCount[fixedBin * kBins + b0], 1u);
    atomicAdd(localUpper[fixedBin * kBins + b0], w1);
  } else {
    ++outsideHere;
  }
}

void main() {
  const uint lid = gl_LocalInvocationID.x;
  const uint slab = gl_WorkGroupID.x * p.slabWords;
  for (uint c = lid; c < kCells; c += gl_WorkGroupSize.x) {
    localCount[c] = 0u;
    localUpper[c] = 0u;
  }
  barrier();

  const vec3 r0 = p.textureFromFixedVoxelRow0.xyz, r1 = p.textureFromFixedVoxelRow1.xyz,
             r2 = p.textureFromFixedVoxelRow2.xyz;
  const vec3 offset = vec3(p.textureFromFixedVoxelRow0.w, p.textureFromFixedVoxelRow1.w, p.textureFromFixedVoxelRow2.w);
  const vec3 stepX = vec3(r0.x, r1.x, r2.x);  // texture step per fixed voxel along x
  const int s = p.strideVoxels;
  const uint groupFirst = gl_WorkGroupID.x * p.samplesPerGroup;
  const uint groupEnd = min(groupFirst + p.samplesPerGroup, p.totalSamples);
  uint outsideHere = 0u;

  for (uint flush = groupFirst; flush < groupEnd; flush += kFlush) {
    const uint flushEnd = min(flush + kFlush, groupEnd);
    for (uint batch = flush; batch < flushEnd; batch += kRun) {
      // This invocation's run of consecutive samples (x fastest).
      uint linear = batch + lid * kPerInvocation;
      const uint runEnd = min(linear + kPerInvocation, groupEnd);
      if (kCompacted) {
        for (; linear < runEnd; ++linear) {
          const uint index = sampledPoints[linear];
          const uint rowIndex = index / uint(p.latticeX);
          const ivec3 ijk = ivec3(index % uint(p.latticeX), rowIndex % uint(p.latticeY), rowIndex / uint(p.latticeY));
          const vec3 cellTc = offset + float(ijk.x * s) * stepX + float(ijk.y * s) * vec3(r0.y, r1.y, r2.y) +
                              float(ijk.z * s) * vec3(r0.z, r1.z, r2.z);
          sampleAt(cellTc, ijk, index, outsideHere);
        }
        continue;
      }
      int i = int(linear % uint(p.latticeX));
      uint rowIndex = linear / uint(p.latticeX);
      int j = int(rowIndex % uint(p.latticeY)), k = int(rowIndex / uint(p.latticeY));
      vec3 rowBase = offset + float(j * s) * vec3(r0.y, r1.y, r2.y) + float(k * s) * vec3(r0.z, r1.z, r2.z);
      for (; linear < runEnd; ++linear) {
        sampleAt(rowBase + float(i * s) * stepX, ivec3(i, j, k), linear, outsideHere);
        if (++i == p.latticeX) {
          i = 0;
          if (++j == p.latticeY) {
            j = 0;
            ++k;
          }
          rowBase = offset + float(j * s) * vec3(r0.y, r1.y, r2.y) + float(k * s) * vec3(r0.z, r1.z, r2.z);
        }
      }
    }
    barrier();
    for (uint c = lid; c < kCells; c += gl_WorkGroupSize.x) {
      const uint count = localCount[c];
      if (count != 0u) {
        const uint at = slab + AF_REGISTRATION_SLAB_HEADER_WORDS + AF_REGISTRATION_SLAB_CELL_WORDS * c;
        const uint upper = localUpper[c];
        const uint low = slabs[at + 1u] + upper;
        slabs[at] += count;
        slabs[at + 1u] = low;
        if (low < upper) slabs[at + 2u] += 1u;  // carry into the high word
        localCount[c] = 0u;
        localUpper[c] = 0u;
      }
    }
    barrier();
  }
  if (outsideHere != 0u) atomicAdd(slabs[slab], outsideHere);
}

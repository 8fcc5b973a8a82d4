// Ray setup and clipping (render/volume/render_settings.h, "Rays"): a ray o + t d with unit d
// and t in mm is cut down to [t0, t1] by the grid's outer faces, half-spaces and a near plane.
// Used by every ray marcher (raycast.comp, drr.comp, project.comp).
#ifndef AF_VOLUME_RAY_GLSL
#define AF_VOLUME_RAY_GLSL

// Clips [t0, t1] to the axis-aligned box [lo, hi] for the ray o + t d (any units, d need not be
// unit). A ray parallel to a face pair outside it empties the interval.
void clipToBox(vec3 o, vec3 d, vec3 lo, vec3 hi, inout float t0, inout float t1) {
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) t1 = -3.4e38;
    } else {
      const float ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      t0 = max(t0, min(ta, tb));
      t1 = min(t1, max(ta, tb));
    }
  }
}

// Clips [t0, t1] to the half-space n . x <= c (plane = (n, c)).
void clipToHalfSpace(vec3 o, vec3 d, vec4 plane, inout float t0, inout float t1) {
  const float nd = dot(plane.xyz, d), excess = dot(plane.xyz, o) - plane.w;
  if (nd == 0.0) {
    if (excess > 0.0) t1 = -3.4e38;
  } else if (nd > 0.0) {
    t1 = min(t1, -excess / nd);
  } else {
    t0 = max(t0, -excess / nd);
  }
}

// The grid's outer faces in voxel coordinates: [-1/2, n - 1/2] per axis.
void clipToGrid(vec3 voxelOrigin, vec3 voxelDir, vec3 dims, inout float t0, inout float t1) {
  clipToBox(voxelOrigin, voxelDir, vec3(-0.5), dims - 0.5, t0, t1);
}

// Integer range [kFirst, kLast] of the lattice t_k = k h inside [t0, t1]; empty when kFirst > kLast.
void latticeRange(float t0, float t1, float h, out int kFirst, out int kLast) {
  kFirst = int(ceil(t0 / h));
  kLast = int(floor(t1 / h));
}

// The adaptive lattice of render/volume/ray_lattice.h, L = (h, a, hMax, opacity correction):
// spacing h up to a mm from the eye, h t / a beyond, at most hMax. latticeIndex is u(t),
// latticePosition its inverse t_k, latticeThickness the length sample k stands for.
float latticeIndex(float t, vec4 L) {
  const float ua = L.y / L.x, b = L.y * L.z / L.x;
  if (t <= L.y) return t / L.x;
  if (t <= b) return ua + ua * log(t / L.y);
  return ua + ua * log(b / L.y) + (t - b) / L.z;
}
float latticePosition(int k, vec4 L) {
  const float ua = L.y / L.x, b = L.y * L.z / L.x, ub = ua + ua * log(b / L.y), uk = float(k);
  if (uk <= ua) return uk * L.x;
  if (uk <= ub) return L.y * exp((uk - ua) / ua);
  return b + (uk - ub) * L.z;
}
float latticeThickness(int k, vec4 L) {
  return L.w > 0.5 ? latticePosition(k + 1, L) - latticePosition(k, L) : L.x;
}

#endif

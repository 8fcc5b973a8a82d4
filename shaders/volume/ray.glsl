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

// The adaptive lattice of render/volume/ray_lattice.h from its uniform (h, a, hMax, opacity
// correction): spacing h up to a mm from the eye, h t / a beyond, at most hMax. The derived
// constants are computed once per ray (makeLattice), not per sample. latticeIndex is u(t),
// latticePosition its inverse t_k, latticeThickness the length sample k stands for.
struct Lattice {
  float h, a, hMax, ua, b, ub, ratio;  // ratio: t_k+1 / t_k in the geometric stretch
  bool correction;
};
Lattice makeLattice(vec4 L) {
  Lattice l;
  l.h = L.x;
  l.a = L.y;
  l.hMax = L.z;
  l.correction = L.w > 0.5;
  l.ua = L.y / L.x;
  l.b = L.y * L.z / L.x;
  l.ub = l.ua + l.ua * log(L.z / L.x);
  l.ratio = exp(L.x / L.y);
  return l;
}
float latticeIndex(float t, Lattice l) {
  if (t <= l.a) return t / l.h;
  if (t <= l.b) return l.ua + l.ua * log(t / l.a);
  return l.ub + (t - l.b) / l.hMax;
}
float latticePosition(int k, Lattice l) {
  const float uk = float(k);
  if (uk <= l.ua) return uk * l.h;
  if (uk <= l.ub) return l.a * exp((uk - l.ua) / l.ua);
  return l.b + (uk - l.ub) * l.hMax;
}
// From t_k itself: in the geometric stretch t_k+1 = t_k exp(h / a); across the joins the closed
// form.
float latticeThickness(int k, float tk, Lattice l) {
  if (!l.correction) return l.h;
  const float uk = float(k);
  if (uk + 1.0 <= l.ua) return l.h;
  if (uk >= l.ua && uk + 1.0 <= l.ub) return tk * (l.ratio - 1.0);
  if (uk >= l.ub) return l.hMax;
  return latticePosition(k + 1, l) - tk;
}

#endif

// The guidewire's X-ray optical depth on the detector, computed analytically in 3-D per ray
// rather than voxelised: the wire is 0.2-0.5 mm thick, below the CT voxel (0.9 mm), so a
// rasterised wire would be all partial volume and its contrast would depend on the grid.
//
// Model. The wire is a tube of constant radius around the inserted polyline, cut into one
// straight cylinder per polyline piece. Neighbouring pieces are cut by the plane that bisects
// their bend (mitre joints), so the pieces tile the tube without gaps or overlaps and a ray's
// chord through the wire is the sum of its exact chords through the pieces. Each pixel averages
// samplesPerAxis^2 rays over its area (the detector integrates over the pixel aperture, so a
// wire thinner than a pixel shows as a faint line, not as aliased dots).
//
// The wire adds (mu_wire - mu_blood) * chord to the tissue's line integral; mu_blood (0.02/mm)
// is below 1% of any wire metal's mu, so the spec's mu is used as the excess directly.
// Typical linear attenuation at an effective 60 keV: stainless steel / nitinol core about
// 1-1.5 /mm, platinum-tungsten tip coil about 8 /mm (NIST XCOM mass attenuation x density).
#pragma once

#include <vector>

#include "core/image.h"
#include "core/math.h"
#include "core/result.h"
#include "geometry/carm_geometry.h"

namespace af::fluoro {

struct GuidewireSpec {
  double diameterMm = 0.36;      // 0.014": the neuro-interventional standard
  double muPerMm = 1.2;          // shaft (steel / nitinol core), excess over blood
  double tipLengthMm = 30.0;     // radio-opaque distal coil
  double tipMuPerMm = 8.0;       // platinum coil
};

Status validateGuidewireSpec(const GuidewireSpec& spec);

// Chord length (mm) of the ray source + t * direction (direction unit, t > 0) through one mitred
// cylinder piece from a to b: inside |x - axis| <= radius, (x - a).startNormal >= 0 and
// (x - b).endNormal <= 0, normals pointing along the wire (from root to tip).
double chordThroughPiece(const Vec3& source, const Vec3& direction, const Vec3& a, const Vec3& b, double radiusMm,
                         const Vec3& startNormal, const Vec3& endNormal);

// Adds the wire's optical depth to `depth` (a geometry.widthPx x geometry.heightPx image) for the
// wire lying along `polylineMm` (root first, tip last; the last tipLengthMm is the tip coil).
// Only pixels near the projected wire are touched. InvalidArgument for a bad spec or image size.
Status addGuidewireDepth(const geometry::CarmGeometry& geometry, const std::vector<Vec3>& polylineMm,
                         const GuidewireSpec& spec, Image& depth, int samplesPerAxis = 3);

}  // namespace af::fluoro

// The cross-section of a straight tube of radius R seen through an isotropic Gaussian point
// spread of standard deviation sigma: the disk convolved with the 2-D Gaussian,
//     P(r) = integral_0^R (rho / s^2) exp(-(r^2 + rho^2) / (2 s^2)) I0(r rho / s^2) d rho,
// as a fraction of the full lumen contrast (P(0) = 1 - exp(-R^2 / (2 s^2))). Blur moves the
// half-maximum contour of a thin vessel inwards (a disk of R = 2 sigma reads 12 % thin at the
// 50 % level) and makes a vessel thinner than about 1.2 sigma vanish below it, so diameters
// measured on the wall are corrected through this model with the point spread estimated from
// the image (cross_section.h). Tabulated once for sigma = 1 (the model scales with sigma).
#pragma once

namespace af::analysis {

// Blurred-disk profile at distance r (both in units of sigma) for a disk of radius q sigma.
double blurredDiskProfile(double r, double q);

// Radius (units of sigma) where the profile of a disk of radius q falls to `level` (0..1 of
// the full contrast); negative when the centre is already below it. Direct (bisection).
double blurredDiskLevelRadius(double q, double level);
// The same from the table (level 0.25, 0.5 or 0.75), for use per centreline point.
double tabulatedLevelRadius(double q, double level);

// The disk radius (units of sigma) whose profile falls to `level` at r (units of sigma): the
// inverse of blurredDiskLevelRadius in q; negative when no tabulated disk fits.
double diskRadiusFromLevelRadius(double r, double level);

// The ratio (r at 25 %  - r at 75 %) / (r at 50 %) of a disk of radius q: a measure of the
// edge's width relative to the vessel, falling monotonically with q; its inverse, for the
// estimate of sigma from a measured profile (negative when out of the table).
double diskRadiusFromEdgeRatio(double ratio);

}  // namespace af::analysis

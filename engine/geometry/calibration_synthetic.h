// Synthetic calibration tables: smooth, seeded, with the magnitudes of a real floor-mounted
// C-arm, for tests, benchmarks and the sample table in assets/calibration/.
//
// Model (gantry frame, see calibration.h): gravity (world -y, the patient lies supine) bends the
// C. The component of gravity across the arm axis, g_perp, makes the detector and source droop
// along g_perp (detectorSagMm, sourceSagMm when the arm is horizontal) and tilts the imaging chain
// about y x g_perp (tiltDeg). On top, each of the nine components gets a seeded smooth wobble
// from low harmonics of the angles (bearing run-out, cable drag), periodic in the primary angle
// so that a full-circle table is continuous across +-180.
#pragma once

#include <cstdint>

#include "core/result.h"
#include "geometry/calibration.h"

namespace af::geometry {

struct SyntheticCalibrationSpec {
  AngleGrid primary{-180.0, 15.0, 24};  // full circle, wraps
  AngleGrid secondary{-90.0, 15.0, 13};
  std::uint64_t seed = 1;
  double detectorSagMm = 2.5;
  double sourceSagMm = 1.0;
  double tiltDeg = 0.2;
  double wobbleMm = 0.3;
  double wobbleDeg = 0.05;
  // Values are rounded to this many decimals (mm, deg) so that files stay short and reproduce
  // exactly; 6 keeps 1e-6 mm, far below any measurement.
  int decimals = 6;
};

Result<CalibrationTable> generateSyntheticCalibration(const SyntheticCalibrationSpec& spec);

// The spec of assets/calibration/sample_calibration.json (primary every 30 deg over the full
// circle, secondary every 15 deg, 4 decimals: 156 samples, a few tens of kB). The geometry tests
// check that the file matches it; AF_WRITE_SAMPLE_CALIBRATION=<path> test_geometry
// "[sample-asset]" rewrites it.
SyntheticCalibrationSpec sampleCalibrationSpec();

}  // namespace af::geometry

// The bead phantom of issue 3: small dense spheres at known world positions in a water block. Each
// bead's centroid in the GPU DRR through a C-arm pose must land within 0.2 mm (detector pixels
// scaled to the isocenter) of where the CPU matrices (geometry::project) put its centre, for ideal
// and calibrated poses: the DRR and the fusion overlay then agree on where anatomy appears.
#include <catch2/catch.hpp>

#include <cmath>

#include "geometry/calibration_json.h"
#include "geometry/calibration_synthetic.h"
#include "geometry/carm_geometry.h"
#include "gpu/gpu_fixture.h"
#include "render/drr_geometry.h"
#include "render/drr_renderer.h"
#include "vk/volume_texture.h"

using namespace af;

namespace {

constexpr double kBeadRadiusMm = 1.0;
constexpr double kVoxelMm = 0.5;
constexpr int kGrid = 64;                 // 32 mm cube centred on the origin (the isocenter)
constexpr double kWaterValue = 200.0;     // mu = 1e-4 * value: water 0.02 /mm
constexpr double kBeadValue = 10000.0;    // steel-like 1.0 /mm

// Within +-11 mm (12 mm from the faces), chosen by a search so that every pair stays >= 3 mm
// apart across the central ray of each pose below: ten separate discs in every projection.
const Vec3 kBeadsMm[] = {{-8, 10, 9}, {9, 10, 1},   {-3, 6, 0}, {-6, 1, -1}, {-10, -9, -9},
                         {-10, 10, 6}, {-6, -5, 3}, {10, 11, -5}, {2, 4, -8}, {0, 4, 11}};

// Partial-volume beads (4^3 sub-samples per boundary voxel), so the centroid is not biased by
// the grid; with beads = false only the water.
Volume beadVolume(bool beads) {
  const Vec3 origin(-0.5 * kVoxelMm * (kGrid - 1));
  Volume v = Volume::create({kGrid, kGrid, kGrid}, VoxelType::UInt16,
                            Volume::axisAlignedWorldFromVoxel(Vec3(kVoxelMm), origin)).value();
  for (int64_t i = 0; i < v.voxelCount(); ++i) v.setStored(i, kWaterValue);
  if (!beads) return v;
  for (const Vec3& c : kBeadsMm) {
    const Vec3 cv = (c - origin) / kVoxelMm;
    const int reach = int(std::ceil(kBeadRadiusMm / kVoxelMm)) + 1;
    for (int k = int(cv.z) - reach; k <= int(cv.z) + reach; ++k)
      for (int j = int(cv.y) - reach; j <= int(cv.y) + reach; ++j)
        for (int i = int(cv.x) - reach; i <= int(cv.x) + reach; ++i) {
          int inside = 0;
          for (int s = 0; s < 64; ++s) {
            const Vec3 sub(i + ((s & 3) + 0.5) / 4 - 0.5, j + (((s >> 2) & 3) + 0.5) / 4 - 0.5, k + ((s >> 4) + 0.5) / 4 - 0.5);
            inside += glm::length(origin + sub * kVoxelMm - c) <= kBeadRadiusMm;
          }
          const double f = inside / 64.0;
          v.setStored(v.index(i, j, k), kWaterValue + f * (kBeadValue - kWaterValue));
        }
  }
  return v;
}

}  // namespace

TEST_CASE("beads found in the GPU DRR land within 0.2 mm of their projected centres", "[gpu][drr][beads]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  const Volume withBeads = beadVolume(true), water = beadVolume(false);
  auto beadTex = vk::uploadVolume(ctx, withBeads);
  auto waterTex = vk::uploadVolume(ctx, water);
  REQUIRE(beadTex.ok());
  REQUIRE(waterTex.ok());
  auto drr = render::DrrRenderer::create(ctx);
  REQUIRE(drr.ok());
  const AttenuationMap att{1e-4, 0.0};

  const auto sampleTable = geometry::loadCalibration(std::string(AF_ASSETS_DIR) + "/calibration/sample_calibration.json");
  REQUIRE(sampleTable.ok());
  geometry::SyntheticCalibrationSpec strong;
  strong.seed = 7;
  strong.detectorSagMm = 6.0;  // a worn C-arm: larger deviations than the sample table
  strong.tiltDeg = 0.6;
  const auto strongTable = geometry::generateSyntheticCalibration(strong);
  REQUIRE(strongTable.ok());

  struct PoseCase {
    const char* name;
    double primary, secondary, rotation;
    const geometry::CalibrationTable* table;
  };
  const PoseCase cases[] = {{"AP 0/0", 0, 0, 0, nullptr},
                            {"LAO 90", 90, 0, 0, nullptr},
                            {"CRA 30", 0, 30, 0, nullptr},
                            {"LAO 30 CRA 20", 30, 20, 0, nullptr},
                            {"LAO 30 CRA 20, sample calibration", 30, 20, 0, &*sampleTable},
                            {"RAO 50 CAUD 25 rot 15, strong calibration", -50, -25, 15, &*strongTable}};
  double worstMm = 0.0;
  for (const PoseCase& c : cases) {
    geometry::CarmPose pose;
    pose.primaryDeg = c.primary;
    pose.secondaryDeg = c.secondary;
    pose.detectorRotationDeg = c.rotation;
    pose.detectorWidthPx = pose.detectorHeightPx = 160;
    pose.pixelPitchMm = {0.45, 0.45};  // 0.3 mm at the isocenter
    const geometry::CarmGeometry g = geometry::computeCarmGeometry(pose, c.table).value();
    const PerspectiveProjection p = render::perspectiveFromCarm(g, 0.25);
    const Image full = drr->lineIntegrals(*beadTex, withBeads.voxelFromWorld(), p, att).value();
    const Image background = drr->lineIntegrals(*waterTex, water.voxelFromWorld(), p, att).value();

    std::vector<Vec2> expected;
    for (const Vec3& b : kBeadsMm) expected.push_back(geometry::project(g, b).pixel);
    const double beadPx = kBeadRadiusMm * g.magnificationAtIsocenter / g.pixelPitchMm.x;
    for (size_t a = 0; a < expected.size(); ++a)
      for (size_t b = a + 1; b < expected.size(); ++b) {
        INFO(c.name << ": beads " << a << " and " << b << " overlap in projection");
        REQUIRE(glm::length(expected[a] - expected[b]) > 2.0 * beadPx + 2.0);
      }
    for (size_t k = 0; k < expected.size(); ++k) {
      // Weighted centroid of the excess over water in a window, each pixel assigned to the
      // nearest expected bead so that close neighbours do not pull on each other.
      const int window = int(std::ceil(beadPx)) + 3;
      const int cu = int(std::lround(expected[k].x)), cv = int(std::lround(expected[k].y));
      REQUIRE(cu - window >= 0);
      REQUIRE(cv - window >= 0);
      REQUIRE(cu + window < g.widthPx);
      REQUIRE(cv + window < g.heightPx);
      double sum = 0.0;
      Vec2 moment(0.0);
      for (int v = cv - window; v <= cv + window; ++v)
        for (int u = cu - window; u <= cu + window; ++u) {
          const Vec2 at(u, v);
          bool nearest = true;
          for (size_t o = 0; o < expected.size(); ++o)
            if (o != k && glm::length(at - expected[o]) < glm::length(at - expected[k])) nearest = false;
          const double excess = double(full.at(u, v)) - background.at(u, v);
          if (!nearest || excess <= 0.0) continue;
          sum += excess;
          moment += excess * at;
        }
      REQUIRE(sum > 0.0);
      const Vec2 centroid = moment / sum;
      const double errorMm = glm::length((centroid - expected[k]) * g.isocenterMmPerPx());
      worstMm = std::max(worstMm, errorMm);
      INFO(c.name << ": bead " << k << " centroid (" << centroid.x << ", " << centroid.y << ") expected ("
                  << expected[k].x << ", " << expected[k].y << "), " << errorMm << " mm at the isocenter");
      CHECK(errorMm <= 0.2);
    }
  }
  WARN("worst bead centroid error " << worstMm << " mm at the isocenter");
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

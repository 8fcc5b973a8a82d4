#include "sim_test_helpers.h"

#include <algorithm>
#include <set>
#include <vector>

using namespace af;
using namespace af::sim;
using af::sim::test::cleanOptions;
using af::sim::test::makePhantom;
using af::sim::test::nearestVoxel;
using af::sim::test::valueNearest;

namespace {

double median(std::vector<double> v) {
  REQUIRE(!v.empty());
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Values of the voxels whose centre lies in `tissue` (by the ground-truth label).
std::vector<double> valuesOfTissue(const Phantom& ph, Tissue tissue) {
  std::vector<double> out;
  const Dims3 d = ph.volume.dims();
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i)
        if (tissueAt(ph.anatomy, transformPoint(ph.fixedFromVoxel, Vec3{double(i), double(j), double(k)})) == tissue)
          out.push_back(ph.volume.valueAt(i, j, k));
  return out;
}

}  // namespace

TEST_CASE("the angio grid is centred on the isocentre with an aligned mask", "[sim][angio]") {
  const Phantom ph = makePhantom(cleanOptions(PhantomKind::Angio, 64));
  CHECK(ph.volume.dims() == Dims3{64, 64, 64});
  CHECK(ph.volume.type() == VoxelType::UInt16);
  CHECK(ph.volume.spacingMm().x == Approx(3.2));
  CHECK(glm::length(ph.volume.centerWorld()) == Approx(0.0).margin(1e-9));
  CHECK(ph.vesselMask.dims() == ph.volume.dims());
  CHECK(ph.vesselMask.type() == VoxelType::UInt8);
  CHECK(ph.vesselMask.worldFromVoxel() == ph.volume.worldFromVoxel());
  CHECK(ph.fixedFromVoxel == ph.volume.worldFromVoxel());
}

TEST_CASE("contrast-filled vessels are far brighter than bone, and bone than tissue", "[sim][angio]") {
  const Phantom ph = makePhantom(cleanOptions(PhantomKind::Angio, 128));
  std::vector<double> vessel;
  for (const VesselSegment& s : ph.anatomy.vessels.segments)
    for (size_t p = 0; p < s.pointsMm.size(); ++p)
      if (s.radiiMm[p] >= 2.0 && s.kind == VesselKind::Artery) {
        const double v = valueNearest(ph.volume, s.pointsMm[p]);
        if (!std::isnan(v)) vessel.push_back(v);  // the trunk starts below the grid
      }
  const double vesselMedian = median(vessel);
  const double white = median(valuesOfTissue(ph, Tissue::WhiteMatter));
  const double bone = median(valuesOfTissue(ph, Tissue::CorticalBone));
  const double air = median(valuesOfTissue(ph, Tissue::Air));
  CHECK(*std::min_element(vessel.begin(), vessel.end()) > 2000.0);
  CHECK(vesselMedian > 2400.0);
  CHECK((white >= 100.0 && white <= 300.0));
  CHECK((bone >= 900.0 && bone <= 1500.0));
  CHECK(air < 100.0);
  CHECK(vesselMedian > 1.5 * bone);
  CHECK(bone > 3.0 * white);
}

TEST_CASE("the vessel mask is the set of voxel centres inside a vessel", "[sim][angio]") {
  PhantomOptions o = cleanOptions(PhantomKind::Angio, 48);
  o.withNoise = true;
  const Phantom ph = makePhantom(o);
  const Dims3 d = ph.volume.dims();
  int64_t vesselVoxels = 0;
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i) {
        const Tissue t = tissueAt(ph.anatomy, transformPoint(ph.fixedFromVoxel, Vec3{double(i), double(j), double(k)}));
        const auto label = VesselLabel(ph.vesselMask.data<uint8_t>()[ph.volume.index(i, j, k)]);
        REQUIRE(label == vesselLabelFromTissue(t));
        vesselVoxels += label != VesselLabel::None;
      }
  CHECK(vesselVoxels > 0);
}

TEST_CASE("the vessel mask contains the centreline wherever the tube covers a voxel centre", "[sim][angio]") {
  // A tube of radius r contains the voxel centre nearest to each axis point when r exceeds the
  // voxel's half diagonal (sqrt(3) / 2 * spacing).
  const Phantom ph = makePhantom(cleanOptions(PhantomKind::Angio, 128));
  const double halfDiagonal = std::sqrt(3.0) / 2.0 * ph.volume.spacingMm().x;
  int checked = 0;
  for (const VesselSegment& s : ph.anatomy.vessels.segments)
    for (size_t p = 0; p < s.pointsMm.size(); ++p) {
      std::array<int64_t, 3> ijk{};
      if (s.radiiMm[p] <= halfDiagonal || !nearestVoxel(ph.vesselMask, s.pointsMm[p], ijk)) continue;
      REQUIRE(ph.vesselMask.valueAt(ijk[0], ijk[1], ijk[2]) != 0.0);
      ++checked;
    }
  CHECK(checked > 200);
}

TEST_CASE("the aneurysm and the nidus show up in the mask and the image", "[sim][angio]") {
  const Phantom ph = makePhantom(cleanOptions(PhantomKind::Angio, 128));
  const double voxelMm3 = std::pow(ph.volume.spacingMm().x, 3);
  const Aneurysm& an = ph.anatomy.vessels.aneurysm;
  const Nidus& ni = ph.anatomy.vessels.nidus;
  int64_t aneurysmVoxels = 0, nidusVoxels = 0;
  double nidusMax = 0.0;
  const Dims3 d = ph.volume.dims();
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i) {
        const Vec3 p = transformPoint(ph.fixedFromVoxel, Vec3{double(i), double(j), double(k)});
        const auto label = VesselLabel(ph.vesselMask.data<uint8_t>()[ph.volume.index(i, j, k)]);
        if (label == VesselLabel::Aneurysm) {
          REQUIRE(glm::length(p - an.centerMm) < an.radiusMm);
          ++aneurysmVoxels;
        }
        if (label == VesselLabel::Nidus) {
          REQUIRE(glm::length(p - ni.centerMm) < 1.3 * ni.radiusMm);
          ++nidusVoxels;
        }
        if (glm::length(p - ni.centerMm) < ni.radiusMm) nidusMax = std::max(nidusMax, ph.volume.valueAt(i, j, k));
      }
  const double sphereVoxels = 4.0 / 3.0 * kPi * std::pow(an.radiusMm, 3) / voxelMm3;
  CHECK(double(aneurysmVoxels) > 0.6 * sphereVoxels);  // the lumen takes the rest
  CHECK(double(aneurysmVoxels) < 1.05 * sphereVoxels);
  CHECK(nidusVoxels > 100);
  CHECK(nidusMax > 1800.0);
  CHECK(valueNearest(ph.volume, an.centerMm) > 2400.0);
}

TEST_CASE("partial volume softens edges; hard mode shows only the tissue values", "[sim][angio]") {
  PhantomOptions o = cleanOptions(PhantomKind::Angio, 48);
  const ModalityContrast& c = modalityContrast(PhantomKind::Angio);
  const std::set<double> table(c.valueByTissue.begin(), c.valueByTissue.end());
  auto countBetween = [&](const Phantom& ph) {
    int64_t n = 0;
    for (int64_t i = 0; i < ph.volume.voxelCount(); ++i) n += table.count(ph.volume.storedAt(i)) == 0;
    return n;
  };
  const Phantom soft = makePhantom(o);
  o.antiAlias = false;
  const Phantom hard = makePhantom(o);
  CHECK(countBetween(hard) == 0);
  CHECK(countBetween(soft) > 1000);
  CHECK(soft.vesselMask.bytes() == hard.vesselMask.bytes());  // the mask is always the hard test
}

TEST_CASE("at the seed's 0.8 mm spacing every vessel of radius >= 1 mm is connected to the trunk", "[sim][angio][seed]") {
  PhantomOptions o = cleanOptions(PhantomKind::Angio, 256);
  const Phantom ph = makePhantom(o);
  const Dims3 d = ph.vesselMask.dims();
  const uint8_t* mask = ph.vesselMask.data<uint8_t>();
  // 26-connected flood fill from the trunk's first voxel inside the grid.
  std::vector<uint8_t> reached(size_t(d.count()), 0);
  std::vector<int64_t> stack;
  const VesselSegment& trunk = ph.anatomy.vessels.segments[0];
  for (const Vec3& p : trunk.pointsMm) {
    std::array<int64_t, 3> ijk{};
    if (nearestVoxel(ph.vesselMask, p, ijk)) {
      stack.push_back(ph.vesselMask.index(ijk[0], ijk[1], ijk[2]));
      break;
    }
  }
  REQUIRE(stack.size() == 1);
  REQUIRE(mask[stack[0]] != 0);
  reached[size_t(stack[0])] = 1;
  while (!stack.empty()) {
    const int64_t n = stack.back();
    stack.pop_back();
    const int64_t i = n % d.x, j = (n / d.x) % d.y, k = n / (d.x * d.y);
    for (int64_t dk = -1; dk <= 1; ++dk)
      for (int64_t dj = -1; dj <= 1; ++dj)
        for (int64_t di = -1; di <= 1; ++di) {
          const int64_t a = i + di, b = j + dj, c = k + dk;
          if (a < 0 || b < 0 || c < 0 || a >= d.x || b >= d.y || c >= d.z) continue;
          const int64_t m = ph.vesselMask.index(a, b, c);
          if (mask[m] && !reached[size_t(m)]) reached[size_t(m)] = 1, stack.push_back(m);
        }
  }
  int checked = 0;
  for (const VesselSegment& s : ph.anatomy.vessels.segments) {
    if (s.kind != VesselKind::Artery) continue;
    for (size_t p = 0; p < s.pointsMm.size(); ++p) {
      std::array<int64_t, 3> ijk{};
      if (s.radiiMm[p] < 1.0 || !nearestVoxel(ph.vesselMask, s.pointsMm[p], ijk)) continue;
      REQUIRE(reached[size_t(ph.vesselMask.index(ijk[0], ijk[1], ijk[2]))]);
      ++checked;
    }
  }
  CHECK(checked > 500);
}

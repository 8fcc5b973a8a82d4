// The simulated fluoroscopy stream: the guidewire appears along its projected centreline and its
// tip advances, frames are deterministic per seed, the FrameSource contract holds, and the C-arm
// may move between frames.
#include <catch2/catch.hpp>

#include <cmath>

#include "fluoro/fluoro_simulator.h"
#include "gpu/gpu_fixture.h"
#include "sim/phantom.h"

using namespace af;
using namespace af::fluoro;

namespace {

const sim::Phantom& ctPhantom() {
  static const sim::Phantom ct = [] {
    sim::PhantomOptions o;
    o.kind = sim::PhantomKind::Ct;
    o.size = 64;
    o.withNoise = false;
    return sim::generatePhantom(o).value();
  }();
  return ct;
}

GuidewirePath avmPath() { return guidewirePathTo(ctPhantom().anatomy.vessels, VesselTarget::AvmFeeder).value(); }

FluoroSimulatorOptions smallOptions() {
  FluoroSimulatorOptions o;
  o.frameCount = 8;
  o.framesPerSecond = 15.0;
  o.wireStartMm = 60.0;
  o.wireSpeedMmPerS = 30.0;  // 2 mm per frame
  return o;
}

// A 128^2 detector at 0.4 mm per pixel at the isocenter, centred on the wire's mid-run tip.
geometry::CarmPose zoomedPose(const GuidewirePath& path, double primaryDeg = 20.0, double secondaryDeg = 10.0) {
  geometry::CarmPose pose;
  pose.primaryDeg = primaryDeg;
  pose.secondaryDeg = secondaryDeg;
  pose.detectorWidthPx = pose.detectorHeightPx = 128;
  pose.pixelPitchMm = {0.6, 0.6};
  pose.isocenterMm = path.pointAt(smallOptions().wireStartMm + 7.0);
  return pose;
}

bool insideDetector(const Vec2& px, int margin, int size) {
  return px.x >= margin && px.y >= margin && px.x <= size - 1 - margin && px.y <= size - 1 - margin;
}

}  // namespace

TEST_CASE("the guidewire appears along its projected centreline and its tip advances", "[gpu][fluoro][guidewire]") {
  AF_REQUIRE_GPU();
  const GuidewirePath path = avmPath();
  FluoroSimulatorOptions o = smallOptions();
  o.quantumNoise = false;  // geometry first; noise has its own tests
  auto sim = FluoroSimulator::create(test::gpu(), ctPhantom().volume, path, fixedPose(zoomedPose(path)), std::nullopt, o);
  REQUIRE(sim.ok());
  double previousInserted = -1.0;
  Vec2 previousTip(0.0);
  for (int i = 0; i < o.frameCount; ++i) {
    const SimulatedFrame f = (*sim)->simulate(i).value();
    CHECK(f.insertedMm == Approx(o.wireStartMm + o.wireSpeedMmPerS * i / o.framesPerSecond));
    CHECK(f.insertedMm > previousInserted);
    CHECK(glm::length(f.tipWorldMm - path.pointAt(f.insertedMm)) < 1e-9);
    if (i > 0) CHECK(glm::length(f.tipPx - previousTip) > 1.0);  // 2 mm per frame: several pixels
    previousInserted = f.insertedMm;
    previousTip = f.tipPx;

    // The wire's depth lies on its projected centreline: >= 95% of it within 2.5 px.
    const auto wire = path.inserted(f.insertedMm);
    std::vector<Vec2> projected;
    for (const Vec3& p : wire) projected.push_back(project(f.geometry, p).pixel);
    auto distanceToWire = [&](const Vec2& px) {
      double best = 1e9;
      for (size_t k = 0; k + 1 < projected.size(); ++k) {
        const Vec2 a = projected[k], ab = projected[k + 1] - a;
        const double t = std::clamp(glm::dot(px - a, ab) / std::max(1e-12, glm::dot(ab, ab)), 0.0, 1.0);
        best = std::min(best, glm::length(px - (a + t * ab)));
      }
      return best;
    };
    double total = 0.0, near = 0.0;
    for (int v = 0; v < 128; ++v)
      for (int u = 0; u < 128; ++u) {
        const double d = f.wireDepth.at(u, v);
        if (d <= 0.0) continue;
        total += d;
        if (distanceToWire(Vec2(u, v)) <= 2.5) near += d;
      }
    REQUIRE(total > 0.0);
    CHECK(near >= 0.95 * total);

    // On the display it is darker than the background beside it (4 px across the wire).
    int samples = 0, darker = 0;
    for (size_t k = 1; k + 1 < projected.size(); k += 2) {
      const Vec2 along = glm::normalize(projected[k + 1] - projected[k - 1]);
      const Vec2 across(-along.y, along.x);
      if (!insideDetector(projected[k], 8, 128)) continue;
      auto at = [&](const Vec2& px) { return f.frame.image.at(int(std::lround(px.x)), int(std::lround(px.y))); };
      const double beside = 0.5 * (at(projected[k] + 4.0 * across) + at(projected[k] - 4.0 * across));
      ++samples;
      darker += at(projected[k]) < beside - 0.01;
    }
    INFO("frame " << i << ": " << darker << " of " << samples << " wire samples darker than beside");
    CHECK(samples >= 10);
    CHECK(darker >= 0.9 * samples);
  }
  // The tip stops at the end of the route.
  CHECK((*sim)->insertedLengthMm(1000000) == Approx(path.lengthMm()));
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("simulated frames are deterministic per seed and serve the FrameSource contract", "[gpu][fluoro][noise]") {
  AF_REQUIRE_GPU();
  const GuidewirePath path = avmPath();
  FluoroSimulatorOptions o = smallOptions();
  o.frameCount = 4;
  o.photonsPerPixel = 2000.0;
  auto make = [&](uint64_t seed) {
    FluoroSimulatorOptions s = o;
    s.seed = seed;
    return FluoroSimulator::create(test::gpu(), ctPhantom().volume, path, fixedPose(zoomedPose(path)), std::nullopt, s)
        .value();
  };
  auto a = make(9), b = make(9), c = make(10);
  CHECK(a->width() == 128);
  CHECK(a->height() == 128);
  CHECK(a->framesPerSecond() == 15.0);
  int count = 0;
  for (;;) {
    auto fa = a->next();
    auto fb = b->next();
    REQUIRE(fa.ok());
    REQUIRE(fb.ok());
    REQUIRE(fa->has_value() == fb->has_value());
    if (!fa->has_value()) break;
    const FluoroFrame& x = **fa;
    CHECK(x.index == count);
    CHECK(x.timeSeconds == Approx(count / 15.0));
    CHECK(x.image.pixels == (**fb).image.pixels);  // bit for bit
    for (float v : x.image.pixels) REQUIRE((v >= 0.0f && v <= 1.0f));
    ++count;
  }
  CHECK(count == 4);
  CHECK_FALSE(a->next().value().has_value());  // stays at the end
  // Random access repeats the stream, and another seed gives other noise on the same scene.
  const SimulatedFrame again = a->simulate(2).value(), other = c->simulate(2).value();
  CHECK(again.counts.pixels == b->simulate(2).value().counts.pixels);
  CHECK(again.tissueDepth.pixels == other.tissueDepth.pixels);
  CHECK(again.counts.pixels != other.counts.pixels);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("the C-arm may move between frames of the stream", "[gpu][fluoro][carm]") {
  AF_REQUIRE_GPU();
  const GuidewirePath path = avmPath();
  FluoroSimulatorOptions o = smallOptions();
  o.frameCount = 5;
  o.quantumNoise = false;
  const geometry::CarmPose start = zoomedPose(path, 170.0, 0.0);
  auto sim = FluoroSimulator::create(test::gpu(), ctPhantom().volume, path, primarySweep(start, 20.0, 5), std::nullopt, o);
  REQUIRE(sim.ok());
  const SimulatedFrame first = (*sim)->simulate(0).value(), last = (*sim)->simulate(4).value();
  // 170 + 20 wraps to -170; the geometry and the tip's pixel follow the pose of each frame.
  const geometry::CarmGeometry expected = geometry::computeCarmGeometry(primarySweep(start, 20.0, 5)(4)).value();
  CHECK(primarySweep(start, 20.0, 5)(4).primaryDeg == Approx(-170.0));
  CHECK(glm::length(last.geometry.sourceWorld - expected.sourceWorld) < 1e-9);
  CHECK(glm::length(last.tipPx - project(expected, last.tipWorldMm).pixel) < 1e-9);
  CHECK(first.tissueDepth.pixels != last.tissueDepth.pixels);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("bad simulator options are rejected with the option named", "[gpu][fluoro][bad-input]") {
  AF_REQUIRE_GPU();
  const GuidewirePath path = avmPath();
  const auto pose = fixedPose(zoomedPose(path));
  struct Bad {
    const char* expect;
    void (*apply)(FluoroSimulatorOptions&);
  };
  const Bad bad[] = {{"frame rate", [](FluoroSimulatorOptions& o) { o.framesPerSecond = 0.0; }},
                     {"frame count", [](FluoroSimulatorOptions& o) { o.frameCount = 0; }},
                     {"dose", [](FluoroSimulatorOptions& o) { o.photonsPerPixel = std::nan(""); }},
                     {"guidewire diameter", [](FluoroSimulatorOptions& o) { o.wire.diameterMm = -1.0; }},
                     {"guidewire speed", [](FluoroSimulatorOptions& o) { o.wireSpeedMmPerS = INFINITY; }},
                     {"DRR step", [](FluoroSimulatorOptions& o) { o.stepMm = 0.0; }}};
  for (const Bad& b : bad) {
    FluoroSimulatorOptions o = smallOptions();
    b.apply(o);
    auto r = FluoroSimulator::create(test::gpu(), ctPhantom().volume, path, pose, std::nullopt, o);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains(b.expect));
  }
  geometry::CarmPose broken = zoomedPose(path);
  broken.sodMm = broken.sidMm + 1.0;
  auto r = FluoroSimulator::create(test::gpu(), ctPhantom().volume, path, fixedPose(broken), std::nullopt, smallOptions());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message, Catch::Contains("frame 0"));
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

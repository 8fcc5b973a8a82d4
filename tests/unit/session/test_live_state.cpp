// The live session's state machine, its on-frame banner and the CPU live-only path, on the CPU.
#include <catch2/catch.hpp>

#include "apps/session/cpu_fluoro_path.h"
#include "apps/session/live_state.h"
#include "apps/session/status_banner.h"

using namespace af;
using namespace af::app;

namespace {
LiveClock::time_point at(double ms) {
  return LiveClock::time_point{} + std::chrono::duration_cast<LiveClock::duration>(std::chrono::duration<double, std::milli>(ms));
}
}  // namespace

TEST_CASE("live state: a failure degrades, the retry backs off and doubles up to the cap, success is full again",
          "[session]") {
  LiveStateMachine m({50.0, 2.0, 300.0});
  REQUIRE(m.state() == LiveState::Full);
  m.onFailure(LiveFailure::DeviceLost, "lost", at(1000));
  CHECK(m.state() == LiveState::Degraded);
  CHECK(m.reason() == LiveFailure::DeviceLost);
  CHECK_FALSE(m.attemptDue(at(1049)));
  CHECK(m.attemptDue(at(1050)));
  // Each failed attempt: the next one waits twice as long, never more than the cap.
  double now = 1050;
  for (double expected : {100.0, 200.0, 300.0, 300.0}) {
    m.onAttemptStarted();
    CHECK(m.state() == LiveState::Recovering);
    CHECK_FALSE(m.attemptDue(at(now + 1e6)));  // no second rebuild while one runs
    m.onAttemptFailed(LiveFailure::DeviceLost, "still lost", at(now));
    CHECK(m.currentDelayMs() == expected);
    CHECK_FALSE(m.attemptDue(at(now + expected - 1)));
    CHECK(m.attemptDue(at(now + expected)));
    now += expected;
  }
  CHECK(m.attemptsSinceFull() == 4);
  m.onAttemptStarted();
  m.onAttemptSucceeded();
  CHECK(m.state() == LiveState::Full);
  CHECK(m.reason() == LiveFailure::None);
  CHECK(m.attemptsSinceFull() == 0);
  REQUIRE(m.failures().size() == 5);
  CHECK_FALSE(m.failures()[0].duringRecovery);
  CHECK(m.failures()[4].duringRecovery);
  // The next failure starts over at the first delay.
  m.onFailure(LiveFailure::OutOfDeviceMemory, "oom", at(now + 10));
  CHECK(m.currentDelayMs() == 50.0);
}

TEST_CASE("live state: a rebuild request is due at once; a failure during a rebuild waits for its result", "[session]") {
  LiveStateMachine m;
  m.requestRebuild(at(0));
  CHECK(m.state() == LiveState::Degraded);
  CHECK(m.reason() == LiveFailure::None);  // loading, not failed
  CHECK(m.attemptDue(at(0)));
  m.onAttemptStarted();
  m.onFailure(LiveFailure::OutOfHostMemory, "the old stack's live-only renderer", at(5));
  CHECK(m.state() == LiveState::Recovering);
  CHECK(m.reason() == LiveFailure::OutOfHostMemory);
  m.onAttemptSucceeded();
  CHECK(m.state() == LiveState::Full);
  CHECK(std::string(liveFailureName(LiveFailure::VolumeLoad)) == "volume_load");
  CHECK(std::string(livePathName(LivePath::CpuFluoroOnly)) == "cpu_fluoro_only");
}

TEST_CASE("status banner: a strip of the colour across the top with black text, the rest untouched", "[session]") {
  Image frame(160, 128, 3);
  for (float& v : frame.pixels) v = 0.5f;
  drawStatusBanner(frame, "LIVE ONLY (CPU) - DEVICE LOST", kBannerRed);
  const int rows = statusBannerRows(128);
  CHECK(rows == 8);
  int ink = 0, strip = 0;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < 160; ++x) {
      const bool black = frame.at(x, y, 0) == 0.0f && frame.at(x, y, 1) == 0.0f;
      ink += black;
      strip += !black && frame.at(x, y, 0) == kBannerRed[0] && frame.at(x, y, 1) == kBannerRed[1];
    }
  CHECK(ink + strip == rows * 160);
  CHECK(ink > 100);  // text: "L" alone is 7 pixels at scale 1
  for (int y = rows; y < 128; ++y) CHECK(frame.at(80, y, 1) == 0.5f);
  // Different words, different ink.
  Image other(160, 128, 3);
  drawStatusBanner(other, "LIVE ONLY (GPU) - LOADING 3D LAYERS", kBannerAmber);
  int differ = 0;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < 160; ++x) differ += (frame.at(x, y, 0) == 0.0f) != (other.at(x, y, 0) == 0.0f);
  CHECK(differ > 20);
}

TEST_CASE("CPU live-only path: the reference processing with the background weights, restarted by reset", "[session]") {
  FluoroBlendSettings blend;
  blend.regions[0] = {0.0, 0.8, true};
  blend.temporalWeight = 0.5;
  blend.sharpenAmount = 1.0;
  Image a(16, 12), b(16, 12);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 16; ++x) a.at(x, y) = float(x) / 16.0f, b.at(x, y) = float(y) / 12.0f;
  CpuFluoroPath cpu;
  const Image first = cpu.render(a, blend);
  REQUIRE(first.channels == 3);
  std::vector<double> state;
  referenceTemporalFilter(a, 0.5, state);
  const Image expectedFirst = referenceUnsharp(state, 16, 12, 1.0);
  CHECK(first.at(5, 5, 1) == Approx(0.8 * expectedFirst.at(5, 5)).margin(1e-6));
  // The second frame continues the filter: half of each frame.
  const Image second = cpu.render(b, blend);
  referenceTemporalFilter(b, 0.5, state);
  const Image expectedSecond = referenceUnsharp(state, 16, 12, 1.0);
  CHECK(second.at(7, 3, 0) == Approx(std::clamp(0.8 * expectedSecond.at(7, 3), 0.0, 1.0)).margin(1e-6));
  // After reset the filter starts from the raw frame again.
  cpu.reset();
  const Image restarted = cpu.render(a, blend);
  CHECK(restarted.pixels == first.pixels);
}

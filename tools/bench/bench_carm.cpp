// bench_carm: time of one C-arm matrix update, averaged over many poses.
//   full_update:   pose validation + calibration interpolation + view + projection + viewport +
//                  Vulkan clip matrices (updateCarmGeometry with a calibration table)
//   ideal_update:  the same without calibration
//   full_update_smooth: the full update along a smooth C-arm trajectory (successive poses 0.1 deg
//                  apart, as while the C-arm moves), where branches and the table cells repeat
//   bare_pinhole:  the naive reference: Rz, Rx from std::sin/cos and general 4x4 products,
//                  P * T * (Rz Rx)^T, no validation, no calibration
// Target (issue 3): full update <= 100 ns on the project machine. Prints one JSON object.
//   bench_carm [--poses N] [--rounds R] [--repeats K]; the reported time is the best of K runs of
//   R passes over N poses (short runs, so that a time slice lost to another process drops out).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "geometry/calibration_synthetic.h"
#include "geometry/carm_geometry.h"

using namespace af;
using namespace af::geometry;

namespace {

// Keeps the compiler from discarding a result it could prove unused.
template <typename T>
inline void doNotOptimize(const T& value) {
  asm volatile("" : : "r"(&value) : "memory");
}

volatile double gSink = 0.0;

Mat4 barePinhole(const CarmPose& p) {
  const Mat4 r = rotationZ(degToRad(p.primaryDeg)) * rotationX(degToRad(p.secondaryDeg));
  // Detector frame at 0/0: axes (-x, -z, -y), origin SID - SOD along +y from the isocenter.
  Mat4 b0(0.0);
  b0[0] = Vec4(-1, 0, 0, 0);
  b0[1] = Vec4(0, 0, -1, 0);
  b0[2] = Vec4(0, -1, 0, 0);
  b0[3] = Vec4(0, 0, 0, 1);
  Mat4 toDetector(1.0);
  toDetector[3] = Vec4(0, 0, p.sidMm - p.sodMm, 1);
  const Mat4 view = toDetector * glm::transpose(r * b0);
  Mat4 proj(0.0);
  proj[0][0] = p.sidMm;
  proj[1][1] = p.sidMm;
  proj[2][2] = 1.0;
  proj[2][3] = -1.0;
  proj[3][3] = p.sidMm;
  return proj * view;
}

template <typename Fn>
double nsPerCall(const std::vector<CarmPose>& poses, int rounds, int repeats, Fn&& fn) {
  double best = 1e300;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < rounds; ++r)
      for (const CarmPose& p : poses) fn(p);
    const auto t1 = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
    best = std::min(best, ns / (static_cast<double>(rounds) * poses.size()));
  }
  return best;
}

int argInt(int argc, char** argv, const char* name, int fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return std::max(1, std::atoi(argv[i + 1]));
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const int poseCount = argInt(argc, argv, "--poses", 4096);
  const int rounds = argInt(argc, argv, "--rounds", 5);
  const int repeats = argInt(argc, argv, "--repeats", 100);

  auto table = generateSyntheticCalibration(SyntheticCalibrationSpec{});
  if (!table.ok()) {
    std::fprintf(stderr, "bench_carm: %s\n", table.error().message.c_str());
    return 1;
  }
  // A C-arm moving through its range: random poses, so that every update hits a new cell.
  std::mt19937_64 rng(42);
  const auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) / 9007199254740992.0);
  };
  std::vector<CarmPose> poses(poseCount);
  for (CarmPose& p : poses) {
    p.primaryDeg = uniform(-180, 180);
    p.secondaryDeg = uniform(-90, 90);
    p.detectorRotationDeg = uniform(-30, 30);
    p.sidMm = uniform(1000, 1300);
    p.sodMm = uniform(700, 850);
    p.principalPointOffsetMm = Vec2(uniform(-2, 2), uniform(-2, 2));
    p.tableOffsetMm = Vec3(uniform(-50, 50), uniform(-50, 50), uniform(-50, 50));
  }

  std::vector<CarmPose> trajectory(poseCount);
  for (int i = 0; i < poseCount; ++i) {
    trajectory[i] = poses[0];
    trajectory[i].primaryDeg = -120.0 + std::fmod(0.1 * i, 240.0);
    trajectory[i].secondaryDeg = 40.0 * std::sin(0.001 * i);
  }

  CarmGeometry g;
  int failures = 0;
  const double fullNs = nsPerCall(poses, rounds, repeats, [&](const CarmPose& p) {
    failures += updateCarmGeometry(p, &table.value(), g).ok() ? 0 : 1;
    doNotOptimize(g);
  });
  const double smoothNs = nsPerCall(trajectory, rounds, repeats, [&](const CarmPose& p) {
    failures += updateCarmGeometry(p, &table.value(), g).ok() ? 0 : 1;
    doNotOptimize(g);
  });
  const double idealNs = nsPerCall(poses, rounds, repeats, [&](const CarmPose& p) {
    failures += updateCarmGeometry(p, nullptr, g).ok() ? 0 : 1;
    doNotOptimize(g);
  });
  Mat4 m(1.0);
  const double bareNs = nsPerCall(poses, rounds, repeats, [&](const CarmPose& p) {
    m = barePinhole(p);
    doNotOptimize(m);
  });
  gSink = g.pixelFromWorld[3][0] + m[3][3];

  std::printf(
      "{\"benchmark\": \"carm_matrix_update\", \"poses\": %d, \"rounds\": %d, \"repeats\": %d, "
      "\"full_update_ns\": %.2f, \"full_update_smooth_ns\": %.2f, \"ideal_update_ns\": %.2f, "
      "\"bare_pinhole_ns\": %.2f, "
      "\"target_full_update_ns\": 100, \"meets_target\": %s, \"failures\": %d}\n",
      poseCount, rounds, repeats, fullNs, smoothNs, idealNs, bareNs, fullNs <= 100.0 ? "true" : "false", failures);
  return failures == 0 ? 0 : 1;
}

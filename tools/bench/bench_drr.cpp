// Benchmark: the GPU DRR through the C-arm (render::perspectiveFromCarm) at 512 x 512, run time
// against error, on two volumes. Prints one JSON object.
//   1. The CT head phantom (256 x 256 x 198): error against the CPU reference (double, trilinear)
//      at a fine step, i.e. the sampling error of each step on the same continuous model.
//   2. An analytic phantom of spheres (water head, bone shell, dense inserts) whose exact line
//      integrals are known in closed form, voxelized with partial volume on a 256^3 grid: both
//      ours (trilinear, midpoint rule) and plastimatch (Siddon, exact for nearest-neighbour
//      voxels) are compared with the analytic truth, so neither is judged by the other's model.
//      --analytic-out DIR writes the voxelized phantom (spheres.nii) and the truth (truth.pfm)
//      for tools/bench/plastimatch_drr.sh; --compare-pfm FILE scores such a DRR against it.
//   bench_drr [--pixels 512] [--repeat 5] [--reference-step 0.1] [--skip-ct] [--skip-cpu-reference]
//             [--analytic-out DIR]
//   bench_drr --compare-pfm plastimatch.pfm --truth DIR/truth.pfm [--scale S]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/timing.h"
#include "core/perspective_projection.h"
#include "geometry/carm_geometry.h"
#include "io/volume_reader.h"
#include "render/drr_geometry.h"
#include "render/drr_renderer.h"
#include "sim/phantom.h"
#include "vk/context.h"
#include "vk/volume_texture.h"

using namespace af;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Errors {
  double rms = 0.0, maxAbs = 0.0, mean = 0.0;  // as fractions of the reference's largest depth
};
Errors compare(const Image& a, const Image& reference) {
  double peak = 0.0, sum2 = 0.0, sum = 0.0, maxAbs = 0.0;
  for (float v : reference.pixels) peak = std::max(peak, double(v));
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = double(a.pixels[i]) - reference.pixels[i];
    sum2 += d * d, sum += d, maxAbs = std::max(maxAbs, std::abs(d));
  }
  const double n = double(a.pixels.size());
  return {std::sqrt(sum2 / n) / peak, maxAbs / peak, sum / n / peak};
}
nlohmann::json errorsJson(const Errors& e) { return {{"rms", e.rms}, {"max_abs", e.maxAbs}, {"mean_signed", e.mean}}; }

// The frontal C-arm (DESIGN.md 0/0), SID 1200, SOD 800: the head at magnification 1.5.
geometry::CarmGeometry frontal(int pixels, double pitchMm) {
  geometry::CarmPose pose;
  pose.detectorWidthPx = pose.detectorHeightPx = pixels;
  pose.pixelPitchMm = {pitchMm, pitchMm};
  return geometry::computeCarmGeometry(pose).value();
}

// ---- analytic phantom --------------------------------------------------------------------
struct Sphere {
  Vec3 c;
  double r, mu;  // mu is added inside (negative: carves a shell)
};
// Invariant under (x, y) -> (-x, -y), a half-turn about z, so RAS and LPS readers (plastimatch
// reads NIfTI through ITK in LPS) see the same object.
std::vector<Sphere> spheres() {
  std::vector<Sphere> s = {{{0, 0, 0}, 90.0, 0.02}, {{0, 0, 0}, 96.0, 0.03}, {{0, 0, 0}, 90.0, -0.03},
                           {{0, 0, -60}, 12.0, 0.01}};
  const Sphere pairs[] = {{{30, 20, 10}, 8.0, 0.04}, {{-45, 10, -30}, 4.0, 0.2}, {{10, -50, 40}, 2.0, 0.5},
                          {{55, -25, 5}, 6.0, 0.08}};
  for (const Sphere& p : pairs) {
    s.push_back(p);
    s.push_back({{-p.c.x, -p.c.y, p.c.z}, p.r, p.mu});
  }
  return s;
}

Volume voxelizeSpheres(int n, double voxelMm) {
  const Vec3 origin(-0.5 * voxelMm * (n - 1));
  // uint16 with a rescale slope: mu up to 0.65 / mm in 1e-5 steps.
  Volume v = Volume::create({n, n, n}, VoxelType::UInt16, Volume::axisAlignedWorldFromVoxel(Vec3(voxelMm), origin), 1e-5, 0.0).value();
  const auto all = spheres();
  const double halfDiagonal = 0.5 * std::sqrt(3.0) * voxelMm;
  auto slab = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Vec3 p = origin + Vec3(i, j, k) * voxelMm;
          double mu = 0.0;
          for (const Sphere& s : all) {
            const double d = glm::length(p - s.c);
            if (d < s.r - halfDiagonal) mu += s.mu;
            else if (d < s.r + halfDiagonal) {  // boundary voxel: 4^3 sub-samples
              int inside = 0;
              for (int q = 0; q < 64; ++q) {
                const Vec3 sub = p + voxelMm * (Vec3((q & 3) + 0.5, ((q >> 2) & 3) + 0.5, (q >> 4) + 0.5) / 4.0 - 0.5);
                inside += glm::length(sub - s.c) <= s.r;
              }
              mu += s.mu * inside / 64.0;
            }
          }
          v.setStored(v.index(i, j, k), std::max(0.0, mu) / 1e-5);
        }
  };
  std::vector<std::thread> pool;
  const int threads = 2;
  for (int t = 0; t < threads; ++t) pool.emplace_back(slab, n * t / threads, n * (t + 1) / threads);
  for (auto& th : pool) th.join();
  return v;
}

Image analyticTruth(const PerspectiveProjection& p) {
  Image image(p.width, p.height);
  const auto all = spheres();
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      const Vec3 w = glm::normalize(p.pixelOriginMm + double(x) * p.duMm + double(y) * p.dvMm - p.sourceMm);
      double sum = 0.0;
      for (const Sphere& s : all) {
        const Vec3 m = s.c - p.sourceMm;
        const double along = glm::dot(m, w), d2 = glm::dot(m, m) - along * along;
        if (d2 < s.r * s.r) sum += s.mu * 2.0 * std::sqrt(s.r * s.r - d2);
      }
      image.at(x, y) = float(sum);
    }
  return image;
}

// PFM (portable float map, grey): what plastimatch drr -t pfm writes. Rows bottom to top when
// the scale is negative (little endian), per the format.
bool writePfm(const Image& image, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  out << "Pf\n" << image.width << " " << image.height << "\n-1.0\n";
  for (int y = image.height - 1; y >= 0; --y) out.write(reinterpret_cast<const char*>(&image.pixels[size_t(y) * image.width]), 4 * image.width);
  return bool(out);
}
Image readPfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0;
  double scale = 0.0;
  in >> magic >> w >> h >> scale;
  in.get();
  if (magic != "Pf" || w < 1 || h < 1) return {};
  Image image(w, h);
  for (int y = h - 1; y >= 0; --y) in.read(reinterpret_cast<char*>(&image.pixels[size_t(y) * w]), 4 * w);
  return in ? image : Image{};
}

// The best of the eight axis flips/transposes against the truth: plastimatch's detector axes
// (row/column order, vup) need not match ours; the phantom's asymmetric inserts make the right
// orientation unambiguous (its error is far below the others').
Image orient(const Image& a, int variant) {
  Image out(a.width, a.height);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      int sx = variant & 1 ? a.width - 1 - x : x, sy = variant & 2 ? a.height - 1 - y : y;
      if (variant & 4) std::swap(sx, sy);
      out.at(x, y) = a.at(sx, sy);
    }
  return out;
}

int comparePfm(const std::string& pfm, const std::string& truthPath, double scale) {
  Image other = readPfm(pfm), truth = readPfm(truthPath);
  if (other.pixels.empty() || truth.pixels.empty() || other.width != truth.width || other.height != truth.height) {
    std::fprintf(stderr, "bench_drr: cannot read '%s' / '%s' as PFM images of one size\n", pfm.c_str(), truthPath.c_str());
    return 1;
  }
  for (float& v : other.pixels) v = float(v * scale);
  nlohmann::json variants = nlohmann::json::array();
  int best = 0;
  Errors bestErrors{1e30, 0, 0};
  for (int k = 0; k < 8; ++k) {
    const Errors e = compare(orient(other, k), truth);
    variants.push_back(e.rms);
    if (e.rms < bestErrors.rms) bestErrors = e, best = k;
  }
  nlohmann::json out = {{"file", pfm}, {"scale", scale}, {"orientation", best}, {"rms_by_orientation", variants},
                        {"error_vs_analytic_fraction_of_max", errorsJson(bestErrors)}};
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int pixels = 512, repeat = 5;
  double referenceStepMm = 0.1, scale = 1.0;
  bool skipCt = false, skipCpuReference = false;
  std::string analyticOut, comparePath, truthPath;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool hasValue = i + 1 < argc;
    if (a == "--pixels" && hasValue) pixels = std::atoi(argv[++i]);
    else if (a == "--repeat" && hasValue) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--reference-step" && hasValue) referenceStepMm = std::atof(argv[++i]);
    else if (a == "--analytic-out" && hasValue) analyticOut = argv[++i];
    else if (a == "--compare-pfm" && hasValue) comparePath = argv[++i];
    else if (a == "--truth" && hasValue) truthPath = argv[++i];
    else if (a == "--scale" && hasValue) scale = std::atof(argv[++i]);
    else if (a == "--skip-ct") skipCt = true;
    else if (a == "--skip-cpu-reference") skipCpuReference = true;  // analytic part: timings only
    else { std::fprintf(stderr, "bench_drr: unknown argument '%s'\n", a.c_str()); return 2; }
  }
  if (!comparePath.empty()) return comparePfm(comparePath, truthPath, scale);

  auto ctx = vk::Context::create({});
  if (!ctx.ok()) { std::fprintf(stderr, "%s\n", ctx.error().message.c_str()); return 1; }
  auto drr = render::DrrRenderer::create(**ctx).value();
  nlohmann::json out;
  out["device"] = (*ctx)->deviceName();
  out["cpu_threads"] = std::thread::hardware_concurrency();
  out["pixels"] = pixels;
  const std::vector<double> steps = {2.0, 1.0, 0.8, 0.5, 0.25};
  auto timeGpu = [&](const vk::VolumeTexture& tex, const Volume& v, const PerspectiveProjection& p, const AttenuationMap& att,
                     Image& image, nlohmann::json& row) {
    std::vector<double> gpuMs, totalMs;
    for (int r = 0; r < repeat; ++r) {
      render::KernelTiming timing;
      image = drr.lineIntegrals(tex, v.voxelFromWorld(), p, att, &timing).value();
      gpuMs.push_back(timing.gpuMs);
      totalMs.push_back(timing.totalMs);
    }
    row["gpu_ms_median"] = median(gpuMs);
    row["total_ms_median"] = median(totalMs);
  };

  if (!skipCt) {
    sim::PhantomOptions o;
    o.kind = sim::PhantomKind::Ct;
    const sim::Phantom ct = sim::generatePhantom(o).value();
    auto tex = vk::uploadVolume(**ctx, ct.volume).value();
    const auto att = AttenuationMap::fromHounsfield();
    const geometry::CarmGeometry g = frontal(pixels, 0.8);  // 410 mm panel: the whole head
    auto t0 = std::chrono::steady_clock::now();
    const Image reference = referenceLineIntegrals(ct.volume, render::perspectiveFromCarm(g, referenceStepMm), att);
    out["ct"]["cpu_reference_ms"] = millisecondsSince(t0);
    out["ct"]["reference_step_mm"] = referenceStepMm;
    out["ct"]["grid"] = {ct.volume.dims().x, ct.volume.dims().y, ct.volume.dims().z};
    nlohmann::json rows = nlohmann::json::array();
    for (double step : steps) {
      nlohmann::json row = {{"step_mm", step}};
      Image image;
      timeGpu(tex, ct.volume, render::perspectiveFromCarm(g, step), att, image, row);
      row["error_vs_reference_fraction_of_max"] = errorsJson(compare(image, reference));
      rows.push_back(row);
    }
    out["ct"]["runs"] = rows;
  }

  // Analytic spheres on a 256^3 grid of 0.8 mm, 0.6 mm detector pixels (0.4 mm at the isocenter).
  auto t0 = std::chrono::steady_clock::now();
  const Volume phantom = voxelizeSpheres(256, 0.8);
  out["analytic"]["voxelize_ms"] = millisecondsSince(t0);
  auto tex = vk::uploadVolume(**ctx, phantom).value();
  const geometry::CarmGeometry g = frontal(pixels, 0.6);
  const Image truth = analyticTruth(render::perspectiveFromCarm(g, 1.0));
  const AttenuationMap att{1.0, 0.0};
  nlohmann::json rows = nlohmann::json::array();
  for (double step : steps) {
    nlohmann::json row = {{"step_mm", step}};
    Image image;
    timeGpu(tex, phantom, render::perspectiveFromCarm(g, step), att, image, row);
    row["error_vs_analytic_fraction_of_max"] = errorsJson(compare(image, truth));
    rows.push_back(row);
  }
  if (!skipCpuReference) {
    t0 = std::chrono::steady_clock::now();
    const Image cpuFine = referenceLineIntegrals(phantom, render::perspectiveFromCarm(g, referenceStepMm), att);
    out["analytic"]["cpu_reference_ms"] = millisecondsSince(t0);
    out["analytic"]["cpu_reference_error_vs_analytic_fraction_of_max"] = errorsJson(compare(cpuFine, truth));
  }
  out["analytic"]["runs"] = rows;
  double peak = 0.0;
  for (float v : truth.pixels) peak = std::max(peak, double(v));
  out["analytic"]["max_depth"] = peak;
  if (!analyticOut.empty()) {
    // plastimatch drr places the grid by origin and spacing only (it ignores the direction
    // cosines), so the export's axes must be the identity in LPS: RAS x and y run backwards.
    // The half-turn symmetry of the phantom makes the voxel array the same object on that grid.
    Volume exported = phantom;
    const double half = 0.5 * 0.8 * 255;
    Mat4 lpsIdentity(1.0);
    lpsIdentity[0][0] = -0.8, lpsIdentity[1][1] = -0.8, lpsIdentity[2][2] = 0.8;
    lpsIdentity[3] = Vec4(half, half, -half, 1.0);
    exported.setWorldFromVoxel(lpsIdentity);
    const Status written = io::writeVolume(exported, analyticOut + "/spheres.nii");
    if (!written.ok() || !writePfm(truth, analyticOut + "/truth.pfm")) {
      std::fprintf(stderr, "bench_drr: cannot write into '%s'\n", analyticOut.c_str());
      return 1;
    }
    out["analytic"]["written"] = analyticOut;
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

#include "sim/phantom.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <cmath>
#include <thread>
#include <vector>

#include "sim/rng.h"

namespace af::sim {

namespace {

Error invalid(const std::string& message) { return makeError(ErrorCode::InvalidArgument, "phantom: " + message); }

Mat4 rigidInverse(const Mat4& m) {
  const Mat3 rT = glm::transpose(Mat3(m));
  Mat4 inv(rT);
  inv[3] = Vec4(-(rT * Vec3(m[3])), 1.0);
  return inv;
}

// Distinct noise streams per kind, so a CT and an MR drawn with the same seed are independent.
uint64_t noiseStreamSeed(uint64_t seed, PhantomKind kind) {
  return splitmix64Mix(seed ^ (0x6a09e667f3bcc909ull * (uint64_t(kind) + 1)));
}

template <typename T>
void storeVoxel(uint8_t* bytes, int64_t index, double stored) {
  constexpr double lo = double(std::numeric_limits<T>::lowest()), hi = double(std::numeric_limits<T>::max());
  reinterpret_cast<T*>(bytes)[index] = T(std::clamp(std::nearbyint(stored), lo, hi));
}

}  // namespace

Status validatePhantomOptions(const PhantomOptions& o) {
  if (o.kind != PhantomKind::Angio && o.kind != PhantomKind::Ct && o.kind != PhantomKind::Mr)
    return invalid("unknown kind " + std::to_string(int(o.kind)));
  AF_TRY(phantomGrid(o.kind, o.size));
  if (std::isnan(o.noiseSigma) || std::isinf(o.noiseSigma) || o.noiseSigma > 1e5)
    return invalid("noise sigma " + std::to_string(o.noiseSigma) + " is not finite or above 1e5 (use < 0 for the default)");
  if (!(o.biasFieldFraction >= 0.0 && o.biasFieldFraction <= 0.5))
    return invalid("bias field fraction " + std::to_string(o.biasFieldFraction) + " is outside [0, 0.5]");
  if (o.threads < 0 || o.threads > 256)
    return invalid("thread count " + std::to_string(o.threads) + " is outside 0..256 (0 = all cores)");
  const Mat4& m = o.movingFromFixed;
  if (!allFinite(m)) return invalid("movingFromFixed has NaN or inf entries");
  if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0)
    return invalid("movingFromFixed is not affine (bottom row must be 0 0 0 1)");
  if (orthonormalityError(m) > 1e-6)
    return invalid("movingFromFixed is not rigid (rotation part not orthonormal, error " +
                   std::to_string(orthonormalityError(m)) + ")");
  if (glm::determinant(Mat3(m)) < 0.0) return invalid("movingFromFixed is a reflection (determinant < 0)");
  if (glm::length(Vec3(m[3])) > 1e5) return invalid("movingFromFixed translation exceeds 1e5 mm");
  if (!allFinite(o.originOffsetMm) || glm::length(o.originOffsetMm) > 1e5)
    return invalid("origin offset is not finite or exceeds 1e5 mm");
  return {};
}

Mat4 phantomWorldFromVoxel(const PhantomGrid& grid, const Vec3& originOffsetMm) {
  const Vec3 halfExtent = 0.5 * grid.spacingMm * Vec3(double(grid.dims.x - 1), double(grid.dims.y - 1),
                                                     double(grid.dims.z - 1));
  return Volume::axisAlignedWorldFromVoxel(grid.spacingMm, originOffsetMm - halfExtent);
}

Tissue tissueAtVoxel(const Phantom& ph, const Vec3& voxel) {
  return tissueAt(ph.anatomy, transformPoint(ph.fixedFromVoxel, voxel));
}

double biasFieldAt(const Dims3& dims, const Vec3& voxel, double fraction) {
  if (fraction == 0.0) return 1.0;
  auto norm = [](double v, int64_t n) { return n > 1 ? 2.0 * v / double(n - 1) - 1.0 : 0.0; };
  const double u = norm(voxel.x, dims.x), v = norm(voxel.y, dims.y), w = norm(voxel.z, dims.z);
  const double g = 0.4 * u - 0.25 * v + 0.2 * w + 0.15 * u * v;  // |weights| sum to 1
  return 1.0 + fraction * g;
}

Result<Phantom> generatePhantom(const PhantomOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  AF_TRY(validatePhantomOptions(o));
  AF_ASSIGN(const PhantomGrid grid, phantomGrid(o.kind, o.size));
  const ModalityContrast& contrast = modalityContrast(o.kind);

  Phantom ph;
  ph.kind = o.kind;
  ph.movingFromFixed = o.movingFromFixed;
  const Mat4 worldFromVoxel = phantomWorldFromVoxel(grid, o.originOffsetMm);
  ph.fixedFromVoxel = rigidInverse(o.movingFromFixed) * worldFromVoxel;
  auto volume = Volume::create(grid.dims, contrast.voxelType, worldFromVoxel, contrast.rescaleSlope,
                               contrast.rescaleIntercept);
  if (!volume) return volume.error().withContext("phantom");
  ph.volume = std::move(volume).value();
  const bool withMask = o.kind == PhantomKind::Angio;
  if (withMask) {
    AF_ASSIGN(ph.vesselMask, Volume::create(grid.dims, VoxelType::UInt8, worldFromVoxel));
  }
  ph.anatomy = buildAnatomy(o.anatomySeed);
  ph.noiseSigma = o.withNoise ? (o.noiseSigma < 0.0 ? contrast.defaultNoiseSigma : o.noiseSigma) : 0.0;

  // The soft edge spans one voxel; rigid motion keeps lengths, so the grid spacing applies in
  // the fixed world too. The geometric mean handles the anisotropic CT/MR voxels.
  const Vec3 sp = grid.spacingMm;
  const double footprintMm = o.antiAlias ? std::cbrt(sp.x * sp.y * sp.z) : 0.0;
  const VesselField field(ph.anatomy.vessels, footprintMm);

  const Dims3 d = grid.dims;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = int(std::clamp<int64_t>(o.threads > 0 ? o.threads : int64_t(hw), 1, d.z));
  ph.threadsUsed = threads;
  const uint64_t noiseSeed = noiseStreamSeed(o.seed, o.kind);
  const double sigma = ph.noiseSigma, slope = contrast.rescaleSlope, intercept = contrast.rescaleIntercept;
  uint8_t* out = ph.volume.bytes().data();
  uint8_t* mask = withMask ? ph.vesselMask.bytes().data() : nullptr;
  const Mat4 fixedFromVoxel = ph.fixedFromVoxel;

  // Slices are handed out dynamically (vessel-dense slices cost more); every voxel is a pure
  // function of its index, so the split does not change a single bit.
  std::atomic<int64_t> nextSlice{0};
  auto worker = [&]() {
    for (int64_t k = nextSlice++; k < d.z; k = nextSlice++) {
      for (int64_t j = 0; j < d.y; ++j) {
        for (int64_t i = 0; i < d.x; ++i) {
          const Vec3 voxel{double(i), double(j), double(k)};
          const Vec3 p = Vec3(fixedFromVoxel * Vec4(voxel, 1.0));
          const AnatomySample s = sampleAnatomy(ph.anatomy, field, contrast, p, footprintMm);
          double value = s.value * biasFieldAt(d, voxel, o.biasFieldFraction);
          const int64_t index = i + d.x * (j + d.y * k);
          if (sigma > 0.0) {
            const Vec2 n = normalPairFromBits(hashIndex(noiseSeed, uint64_t(index)));
            if (contrast.ricianNoise) {
              const double re = value + sigma * n.x, im = sigma * n.y;
              value = std::sqrt(re * re + im * im);
            } else {
              value += sigma * n.x;
            }
          }
          const double stored = (value - intercept) / slope;
          switch (contrast.voxelType) {
            case VoxelType::UInt16: storeVoxel<uint16_t>(out, index, stored); break;
            case VoxelType::Int16: storeVoxel<int16_t>(out, index, stored); break;
            case VoxelType::UInt8: storeVoxel<uint8_t>(out, index, stored); break;
            case VoxelType::Float32: reinterpret_cast<float*>(out)[index] = float(stored); break;
          }
          if (mask) mask[index] = uint8_t(vesselLabelFromTissue(s.tissue));
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();

  ph.generationSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return ph;
}

}  // namespace af::sim

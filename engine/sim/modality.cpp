#include "sim/modality.h"

#include <algorithm>
#include <cmath>

namespace af::sim {

const char* phantomKindName(PhantomKind kind) {
  switch (kind) {
    case PhantomKind::Angio: return "angio";
    case PhantomKind::Ct: return "ct";
    case PhantomKind::Mr: return "mr";
  }
  return "unknown";
}

Result<PhantomKind> phantomKindFromName(const std::string& name) {
  for (PhantomKind k : {PhantomKind::Angio, PhantomKind::Ct, PhantomKind::Mr})
    if (name == phantomKindName(k)) return k;
  return makeError(ErrorCode::InvalidArgument,
                   "unknown phantom kind '" + name + "' (expected angio, ct or mr)");
}

namespace {

using V = std::array<double, kTissueCount>;

// Order of every table: Air, SoftTissue, CorticalBone, Diploe, Csf, GreyMatter, WhiteMatter,
// Ventricle, Tumour, Artery, Vein, Aneurysm, Nidus.

ModalityContrast makeAngio() {
  // Contrast-filled arteries dominate; bone is moderately bright (iodine absorbs more than bone
  // at these energies), soft tissue barely separates. Air is above zero so that noise is not
  // clipped at the uint16 floor. The vein fills early (AVM shunt) but diluted, the nidus too.
  ModalityContrast c;
  c.valueByTissue = V{40, 180, 1400, 1050, 150, 230, 215, 150, 260, 2600, 2200, 2500, 2400};
  c.voxelType = VoxelType::UInt16;
  c.defaultNoiseSigma = 40.0;
  return c;
}

ModalityContrast makeCt() {
  // Non-contrast head CT in HU, stored as int16 with the usual DICOM shift (stored = HU + 1024,
  // intercept -1024) so that consumers exercise the rescale path. Grey above white matter.
  ModalityContrast c;
  c.valueByTissue = V{-1000, -40, 1700, 1000, 5, 40, 30, 5, 70, 45, 42, 50, 45};
  c.voxelType = VoxelType::Int16;
  c.rescaleIntercept = -1024.0;
  c.defaultNoiseSigma = 6.0;
  return c;
}

ModalityContrast makeMr() {
  // T1-weighted: fat (scalp, diploe marrow) bright, white above grey, CSF and cortical bone
  // dark, tumour hypointense, fast arterial flow a flow void, slow flow in the aneurysm brighter.
  ModalityContrast c;
  c.valueByTissue = V{0, 800, 30, 450, 120, 420, 620, 120, 300, 80, 100, 250, 100};
  c.voxelType = VoxelType::UInt16;
  c.defaultNoiseSigma = 12.0;
  c.ricianNoise = true;
  return c;
}

}  // namespace

const ModalityContrast& modalityContrast(PhantomKind kind) {
  static const ModalityContrast angio = makeAngio(), ct = makeCt(), mr = makeMr();
  switch (kind) {
    case PhantomKind::Angio: return angio;
    case PhantomKind::Ct: return ct;
    case PhantomKind::Mr: return mr;
  }
  return angio;
}

Result<PhantomGrid> phantomGrid(PhantomKind kind, int size) {
  if (size == 0) size = kSeedPhantomSize;
  AF_TRY(checkRange(size, kPhantomSizeRange, "phantom size"));  // 0 became the seed's above
  PhantomGrid g;
  switch (kind) {
    case PhantomKind::Angio: g.fieldOfViewMm = Vec3(204.8); break;
    case PhantomKind::Ct: g.fieldOfViewMm = Vec3(230.4, 230.4, 198.0); break;
    case PhantomKind::Mr: g.fieldOfViewMm = Vec3(240.0, 240.0, 198.0); break;
  }
  const int64_t n = size;
  const int64_t nz = kind == PhantomKind::Angio
                         ? n
                         : std::max<int64_t>(1, int64_t(std::lround(198.0 * double(n) / 256.0)));
  g.dims = Dims3{n, n, nz};
  g.spacingMm = g.fieldOfViewMm / Vec3(double(g.dims.x), double(g.dims.y), double(g.dims.z));
  return g;
}

}  // namespace af::sim

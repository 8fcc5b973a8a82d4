#include "render/fusion_renderer.h"

#include <chrono>
#include <cstring>
#include <limits>

#include "core/mesh_topology.h"
#include "render/fusion_impl.h"
#include "render/preintegration.h"
#include "render/volume/empty_space_grid.h"
#include "shared/fusion.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::render {

using namespace fusion_detail;


Result<std::unique_ptr<FusionRenderer>> FusionRenderer::create(const vk::Context& ctx, int widthPx, int heightPx) {
  if (widthPx < 1 || heightPx < 1) return makeError(ErrorCode::InvalidArgument, "fusion image size must be positive");
  if (!ctx.fragmentStores())
    return makeError(ErrorCode::DeviceUnavailable, ctx.deviceName() + " cannot write storage buffers from fragment shaders "
                                                   "(fragmentStoresAndAtomics), which the fluoroscopy filter needs");
  auto impl = std::make_unique<Impl>();
  impl->ctx = &ctx;
  AF_ASSIGN(impl->targets, createFusionTargets(ctx, uint32_t(widthPx), uint32_t(heightPx)));
  try {
    const size_t pixelBytes = impl->pixelCount() * sizeof(float);
    impl->linear = vk::Sampler::clampToEdge(ctx, VK_FILTER_LINEAR);
    impl->uniforms = vk::Buffer(ctx, sizeof(gpu::FusionUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUse::Upload);
    impl->raw = vk::Buffer(ctx, pixelBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Upload);
    std::memset(impl->raw.mapped(), 0, pixelBytes);
    impl->history = vk::Buffer(ctx, pixelBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                               vk::MemoryUse::DeviceLocal);
    impl->readback = vk::Buffer(ctx, impl->pixelCount() * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::Readback);
    impl->queries = vk::TimestampQueries(ctx, kTsCount);
    impl->commands = vk::ReusableCommands(ctx);
    // The blend (with the fluoroscopy filters) runs in every frame; the layer pipelines wait for layers.
    impl->pipelines.blend = createBlendPipeline(ctx, impl->targets.clearPass);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the fusion renderer failed: ") + e.what());
  }
  return std::unique_ptr<FusionRenderer>(new FusionRenderer(std::move(impl)));
}

FusionRenderer::FusionRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FusionRenderer::~FusionRenderer() = default;
int FusionRenderer::width() const { return int(impl_->targets.width); }
int FusionRenderer::height() const { return int(impl_->targets.height); }
void FusionRenderer::setReadBack(bool readBack) { impl_->readBack = readBack; }
void FusionRenderer::setReadBackRgba8(bool rgba8) { impl_->readBackRgba8 = rgba8; }
const vk::Image& FusionRenderer::outputImage() const { return impl_->targets.output; }
bool FusionRenderer::meshBackFacesCulled() const { return impl_->mesh && impl_->mesh->closedOutward; }

Status FusionRenderer::setMesh(const Mesh* mesh, const std::array<double, 3>& rgb, double ambient) {
  impl_->mesh.reset();
  impl_->haveLayer = false;
  if (!mesh || mesh->empty()) return {};
  AF_TRY(validateMesh(*mesh, "vessel mesh"));
  if (!mesh->hasNormals()) return makeError(ErrorCode::InvalidArgument, "vessel mesh has no normals");
  try {
    std::vector<float> interleaved(mesh->vertexCount() * 6);
    for (size_t i = 0; i < mesh->vertexCount(); ++i) {
      std::memcpy(&interleaved[i * 6], &mesh->positionsMm[i], 3 * sizeof(float));
      std::memcpy(&interleaved[i * 6 + 3], &mesh->normals[i], 3 * sizeof(float));
    }
    MeshLayerGpu gpuMesh;
    gpuMesh.vertices = vk::uploadBuffer(*impl_->ctx, interleaved.data(), interleaved.size() * sizeof(float),
                                        VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    gpuMesh.indices = vk::uploadBuffer(*impl_->ctx, mesh->indices.data(), mesh->indices.size() * sizeof(uint32_t),
                                       VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    gpuMesh.indexCount = uint32_t(mesh->indices.size());
    gpuMesh.rgb = rgb;
    gpuMesh.ambient = ambient;
    gpuMesh.closedOutward = analyzeTopology(*mesh).consistentlyOriented() && enclosedVolumeMm3(*mesh) > 0.0;
    if (!impl_->pipelines.mesh.valid()) impl_->pipelines.mesh = createMeshPipeline(*impl_->ctx, impl_->targets.clearPass);
    impl_->mesh = std::move(gpuMesh);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("uploading the vessel mesh failed: ") + e.what());
  }
  return {};
}

Status FusionRenderer::setSoftTissue(const SoftTissueLayer* layer) {
  impl_->soft.reset();
  impl_->haveLayer = false;
  if (!layer || !layer->volume) return {};
  AF_TRY(validateSlab(layer->slab));
  if (!allFinite(layer->movingFromFixed)) return makeError(ErrorCode::InvalidArgument, "registration matrix is not finite");
  if (!(layer->samplesPerVoxel >= 0.25 && layer->samplesPerVoxel <= 16.0))
    return makeError(ErrorCode::InvalidArgument, "samples per voxel must be in [0.25, 16]");
  SoftTissueGpu s;
  AF_ASSIGN(s.texture, vk::uploadVolume(*impl_->ctx, *layer->volume));
  s.movingFromFixed = layer->movingFromFixed;
  s.fixedFromVoxel = glm::inverse(layer->movingFromFixed) * layer->volume->worldFromVoxel();
  s.dims = layer->volume->dims();
  const Vec3 spacing = layer->volume->spacingMm();
  s.sliceSpacingMm = std::min({spacing.x, spacing.y, spacing.z}) / layer->samplesPerVoxel;
  s.cull = layer->cullTransparentSlices;
  s.preintegrated = layer->preintegrated;
  // The slab culls by the volume renderers' one empty-space grid, built on the GPU, its 4-voxel
  // bricks merged into 8-voxel ones (fewer corners to sort by depth each frame).
  AF_ASSIGN(s.bricks, EmptySpaceGrid::buildRanges(*impl_->ctx, s.texture, 2));
  try {
    vk::GraphicsPipeline& pipeline = s.preintegrated ? impl_->pipelines.slicePreintegrated : impl_->pipelines.slice;
    if (!pipeline.valid()) pipeline = createSlicePipeline(*impl_->ctx, impl_->targets.clearPass, s.preintegrated);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the slab pipeline failed: ") + e.what());
  }
  impl_->soft = std::move(s);
  return updateSoftTissue(layer->slab, layer->transferFunction);
}

Status FusionRenderer::updateSoftTissue(const Slab& slab, const TransferFunction& tf) {
  if (!impl_->soft) return makeError(ErrorCode::InvalidArgument, "no soft-tissue layer to update");
  AF_TRY(validateSlab(slab));
  SoftTissueGpu& s = *impl_->soft;
  s.slab = slab;
  const bool tfChanged = !s.tf || s.tf->points().size() != tf.points().size() || s.tf->table() != tf.table();
  if (tfChanged) {
    try {
      if (s.preintegrated) {
        const PreintegrationTable table = PreintegrationTable::build(tf, s.sliceSpacingMm);
        s.tfTable = uploadTransferTable(*impl_->ctx, table.table(), PreintegrationTable::kSize, PreintegrationTable::kSize);
      } else {
        s.tfTable = uploadTransferTable(*impl_->ctx, tf.table(), TransferFunction::kTableSize, 1);
      }
    } catch (const vk::VulkanError& e) {
      return makeError(ErrorCode::DeviceLost, std::string("uploading the transfer function failed: ") + e.what());
    }
    s.tf = tf;
    impl_->updateVisibleBricks();
  }
  return {};
}

void FusionRenderer::Impl::updateVisibleBricks() {
  SoftTissueGpu& s = *soft;
  s.visibleBrickCorners.clear();
  s.visibleHull.clear();
  // A k-DOP hugs the head far better than a box: its diagonal faces cut the box's air corners,
  // about a fifth of a face-on slice's area for an ellipsoid.
  const Vec3 directions[9] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, -1, 0},
                              {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1}};
  double dMin[9], dMax[9];
  for (int d = 0; d < 9; ++d) {
    dMin[d] = std::numeric_limits<double>::infinity();
    dMax[d] = -dMin[d];
  }
  const BrickRange& b = s.bricks;
  for (int64_t z = 0; z < b.bricks.z; ++z)
    for (int64_t y = 0; y < b.bricks.y; ++y)
      for (int64_t x = 0; x < b.bricks.x; ++x) {
        const size_t i = size_t(x + b.bricks.x * (y + b.bricks.y * z));
        if (s.tf->maxExtinction(b.minValue[i], b.maxValue[i]) <= 0.0) continue;
        const Vec3 lo = Vec3(double(x), double(y), double(z)) * double(b.brickSize) - 0.5;
        const Vec3 hi = glm::min(lo + double(b.brickSize) + 1.0,
                                 Vec3(double(s.dims.x), double(s.dims.y), double(s.dims.z)) - 0.5);
        for (int c = 0; c < 8; ++c) {
          const Vec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
          s.visibleBrickCorners.push_back(transformPoint(s.fixedFromVoxel, corner));
          for (int d = 0; d < 9; ++d) {
            const double p = glm::dot(directions[d], corner);
            dMin[d] = std::min(dMin[d], p);
            dMax[d] = std::max(dMax[d], p);
          }
        }
      }
  if (s.visibleBrickCorners.empty()) return;
  // d . v <= max with v = M x + t (voxelFromFixed) is (M^T d) . x <= max - d . t; likewise -d.
  const Mat4 voxelFromFixed = glm::inverse(s.fixedFromVoxel);
  const Mat3 m(voxelFromFixed);
  const Vec3 t(voxelFromFixed[3]);
  for (int d = 0; d < 9; ++d) {
    const Vec3 n = glm::transpose(m) * directions[d];
    const double len = glm::length(n);
    s.visibleHull.push_back({n / len, (dMax[d] - glm::dot(directions[d], t)) / len});
    s.visibleHull.push_back({-n / len, (glm::dot(directions[d], t) - dMin[d]) / len});
  }
}

SliceGeometry FusionRenderer::Impl::buildSlices(const geometry::CarmGeometry& g) const {
  const SoftTissueGpu& s = *soft;
  std::vector<HalfSpace> region = gridHalfSpaces(s.dims, s.fixedFromVoxel);
  const std::vector<HalfSpace> slabPlanes = slabHalfSpaces(s.slab);
  region.insert(region.end(), slabPlanes.begin(), slabPlanes.end());
  if (s.cull) {
    // Clip the slices to the hull of the bricks the TF can see: the air around the head costs
    // no fragments.
    if (s.visibleHull.empty()) return {};
    region.insert(region.end(), s.visibleHull.begin(), s.visibleHull.end());
  }
  const Vec3 ray = -g.detectorNormalWorld;  // source towards detector
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  // Depth range of the TF-visible bricks that touch the slab (or of the whole grid without culling).
  const auto consider = [&](const std::vector<Vec3>& corners) {
    for (size_t b = 0; b < corners.size(); b += 8) {
      bool outside = false;
      for (const HalfSpace& h : slabPlanes) {
        bool allOut = true;
        for (int c = 0; c < 8; ++c) allOut = allOut && glm::dot(h.normal, corners[b + c]) > h.offset;
        outside = outside || allOut;
      }
      if (outside) continue;
      for (int c = 0; c < 8; ++c) {
        const double d = glm::dot(corners[b + c] - g.sourceWorld, ray);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
    }
  };
  if (s.cull) {
    consider(s.visibleBrickCorners);
  } else {
    std::vector<Vec3> grid;
    for (int c = 0; c < 8; ++c)
      grid.push_back(transformPoint(s.fixedFromVoxel, {(c & 1) ? double(s.dims.x) - 0.5 : -0.5,
                                                       (c & 2) ? double(s.dims.y) - 0.5 : -0.5,
                                                       (c & 4) ? double(s.dims.z) - 0.5 : -0.5}));
    consider(grid);
  }
  if (!(lo <= hi)) return {};
  return buildSlabSlices(region, g.sourceWorld, ray, s.sliceSpacingMm, std::max(lo, 1.0), hi);
}

void FusionRenderer::Impl::fillUniforms(const geometry::CarmGeometry& g, const FluoroBlendSettings& b,
                                        bool advanceFilter, bool resetFilter, gpu::FusionUniforms& u) const {
  u.clipFromWorld = m4(g.clipFromWorld);
  u.sourceMm = v4(g.sourceWorld);
  u.framebuffer = {float(targets.width), float(targets.height), 0, 0};
  if (mesh) u.meshColor = {float(mesh->rgb[0]), float(mesh->rgb[1]), float(mesh->rgb[2]), float(mesh->ambient)};
  if (soft) {
    u.textureFromWorld = m4(soft->texture.textureFromWorld * soft->movingFromFixed);
    const TransferFunction& tf = *soft->tf;
    const double range = tf.valueMax() - tf.valueMin();
    // u = (value - min) / range with value = sample * valueScale + valueOffset (classify.glsl).
    const double scale = soft->texture.valueScale / range;
    const double offset = (soft->texture.valueOffset - tf.valueMin()) / range;
    u.valueToTf = {float(scale), float(offset), float(soft->sliceSpacingMm), 0};
    u.sliceParams = v4(-g.detectorNormalWorld, soft->sliceSpacingMm);
  }
  auto weights = [&](auto field) {
    return gpu::vec4{float(field(b.regions[0])), float(field(b.regions[1])), float(field(b.regions[2])), 0.0f};
  };
  u.layerWeight = weights([](const RegionBlend& r) { return r.layerWeight; });
  u.fluoroWeight = weights([](const RegionBlend& r) { return r.fluoroWeight; });
  u.useProcessed = weights([](const RegionBlend& r) { return r.useProcessed ? 1.0 : 0.0; });
  u.fluoroTint = {float(b.tint[0]), float(b.tint[1]), float(b.tint[2]), 1.0f};
  u.fluoroFilter = {resetFilter ? 1.0f : float(b.temporalWeight), float(b.sharpenAmount), advanceFilter ? 1.0f : 0.0f, 0.0f};
}

}  // namespace af::render

#include "render/volume/volume_renderer.h"

#include "render/volume/volume_renderer_impl.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include "render/loop_limit.h"
#include "render/preintegration.h"
#include "render/table_texture.h"
#include "render/volume/transfer_tables.h"
#include "shared/volume_render.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/vk_check.h"
#include "volume/preclassify.comp.h"
#include "volume/preintegrate.comp.h"
#include "volume/raycast.comp.h"

namespace af::render {

using namespace volume_detail;

namespace {

VariantKey variantOf(const VolumeRenderSettings& s) {
  const bool dvr = s.mode == CompositeMode::Dvr;
  return {int(s.mode), dvr ? int(s.classification) : int(Classification::Post), int(s.interpolation),
          (dvr && s.shading) ? 1 : 0, s.gradient == GradientOperator::Sobel ? 1 : 0, s.emptySpaceSkipping ? 1 : 0,
          dvr ? (s.gradientOpacity.empty() ? 0 : 1) | (s.widgets.empty() ? 0 : 2) : 0, s.adaptive.enabled ? 1 : 0};
}

ClassificationKey keyOf(const VolumeRenderSettings& s) {
  ClassificationKey k;
  k.tf = s.transferFunction.toJson();
  for (const auto& p : s.gradientOpacity) k.gradientOpacity.emplace_back(p.gradientPerMm, p.factor);
  k.widgets = s.widgets.toJson();
  k.classification = s.classification;
  k.stepMm = s.classification == Classification::Preintegrated ? s.stepMm : 0.0;
  return k;
}

// The state-independent skipping criterion of the mode (brick_visibility.comp); tf: the 1-D
// function DVR classifies with (Impl::classifiedTf).
BrickCriterion criterionOf(const VolumeRenderSettings& s, const TransferFunction& tf) {
  BrickCriterion c;
  if (s.mode == CompositeMode::Dvr) {
    c.kind = BrickCriterion::TransferFunction;
    c.tfValueMin = tf.valueMin();
    c.tfValueMax = tf.valueMax();
  } else if (s.mode == CompositeMode::Iso) {
    c.kind = BrickCriterion::IsoValue;
    c.a = s.isoValue;
  } else if (s.mode == CompositeMode::XraySum) {
    c.kind = BrickCriterion::Attenuation;
    c.a = s.attenuation.muPerValue;
    c.b = s.attenuation.muOffset;
  }
  return c;
}

}  // namespace

VolumeRenderer::VolumeRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VolumeRenderer::~VolumeRenderer() = default;
const EmptySpaceGrid& VolumeRenderer::grid() const { return *impl_->grid; }

Result<std::unique_ptr<VolumeRenderer>> VolumeRenderer::create(const vk::Context& ctx) {
  auto impl = std::make_unique<Impl>();
  impl->ctx = &ctx;
  try {
    impl->frame = vk::FrameContext(ctx);
    impl->linear = vk::Sampler::clampToEdge(ctx, VK_FILTER_LINEAR);
    impl->nearest = vk::Sampler::clampToEdge(ctx, VK_FILTER_NEAREST);
    using B = vk::BindingType;
    impl->preintegrateKernel = vk::Kernel(
        ctx, vk::describeKernel("preintegrate", k_preintegrate_comp_spv, {B::CombinedImageSampler, B::StorageImage}, 16));
    impl->preclassifyKernel = vk::Kernel(
        ctx, vk::describeKernel("preclassify", k_preclassify_comp_spv,
                                {B::CombinedImageSampler, B::CombinedImageSampler, B::StorageImage}, 16));
    impl->uniforms = vk::Buffer(ctx, sizeof(gpu::VolumeRenderUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                vk::MemoryUse::Upload);
    impl->queries = vk::TimestampQueries(ctx, 4);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the volume ray caster failed: ") + e.what());
  }
  AF_ASSIGN(EmptySpaceGrid grid, EmptySpaceGrid::create(ctx));
  impl->grid = std::move(grid);
  return std::unique_ptr<VolumeRenderer>(new VolumeRenderer(std::move(impl)));
}

Status VolumeRenderer::setVolume(const Volume& volume) {
  Impl& m = *impl_;
  m.frame.wait();
  AF_ASSIGN(vk::VolumeTexture tex, vk::uploadVolume(*m.ctx, volume));
  m.texture = std::move(tex);
  m.dims = volume.dims();
  m.worldFromVoxel = volume.worldFromVoxel();
  m.gridNeedsBuild = true;
  m.gridCriterion.reset();
  m.built.reset();  // the pre-classified volume depends on the voxels
  m.bound = {};  // a new volume: measure the result bound again
  return {};
}

Status VolumeRenderer::Impl::ensureKernel(const VariantKey& key) {
  if (kernels.count(key)) return {};
  try {
    using B = vk::BindingType;
    const auto& [mode, cls, interp, shade, sobel, skip, gradientTf, adaptive] = key;
    const vk::KernelDesc d = vk::describeKernel(
        "raycast", k_raycast_comp_spv,
        {B::CombinedImageSampler, B::CombinedImageSampler, B::CombinedImageSampler, B::CombinedImageSampler,
         B::StorageBuffer, B::StorageImage, B::StorageBuffer, B::UniformBuffer, B::CombinedImageSampler,
         B::StorageBuffer},
        0,
        {uint32_t(mode), uint32_t(cls), uint32_t(interp), uint32_t(shade), uint32_t(sobel), uint32_t(skip),
         uint32_t(gradientTf), uint32_t(adaptive)});
    kernels.emplace(key, vk::Kernel(*ctx, d));
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating a ray-cast pipeline failed: ") + e.what());
  }
  return {};
}

void VolumeRenderer::Impl::prepareClassification(VkCommandBuffer cmd, const VolumeRenderSettings& s, bool& rebuilt) {
  ClassificationKey key = keyOf(s);
  rebuilt = false;
  if (built && *built == key) return;
  rebuilt = true;
  classifiedTf = coveringWidgets(s.transferFunction, s.widgets);
  const TransferFunction& tf = *classifiedTf;
  const std::vector<float> table = transferTable(tf, AF_TF_TABLE_SIZE);
  frame.retire(std::move(tfTable));
  tfTable = uploadTransferTable(*ctx, table, AF_TF_TABLE_SIZE, 1);
  grid->setVisibilityPrefix(visibilityPrefix(table, tf, s.widgets));
  gridCriterion.reset();  // the transfer function's visibility changed

  double gradientMax = 1.0;
  frame.retire(std::move(gradientTable));
  gradientTable = uploadTransferTable(*ctx, gradientFactorTable(s.gradientOpacity, kGradientTableSize, gradientMax),
                                      kGradientTableSize, 1);
  frame.retire(std::move(widgetTable));
  widgetTable = s.widgets.empty() ? uploadTransferTable(*ctx, std::vector<float>(4, 0.0f), 1, 1)
                                  : uploadTransferTable(*ctx, s.widgets.table(), TransferWidgets::kTableValues,
                                                        TransferWidgets::kTableGradients);

  const gpu::vec4 valueMap = v4(texture->valueScale, texture->valueOffset, tf.valueMin(), 1.0 / (tf.valueMax() - tf.valueMin()));
  frame.retire(std::move(preintegrated));
  frame.retire(std::move(classified));
  if (s.classification == Classification::Preintegrated) {
    preintegrated = vk::Image(*ctx, {VK_IMAGE_TYPE_2D, VK_FORMAT_R32G32B32A32_SFLOAT,
                                     {kPreintegrationSize, kPreintegrationSize, 1},
                                     VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, VK_IMAGE_ASPECT_COLOR_BIT});
    vk::imageBarrier(cmd, preintegrated.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    struct { int32_t size, steps; float segmentMm, pad; } push{kPreintegrationSize, kPreintegrationSteps, float(s.stepMm), 0.0f};
    preintegrateKernel.dispatch(cmd,
                                {vk::DescriptorRef::sampledImage(tfTable.view(), nearest.handle()),
                                 vk::DescriptorRef::storageImage(preintegrated.view())},
                                &push, kPreintegrationSize / 8, kPreintegrationSize / 8);
  }
  if (s.classification == Classification::Pre) {
    classified = vk::Image(*ctx, {VK_IMAGE_TYPE_3D, kClassifiedFormat,
                                  {uint32_t(dims.x), uint32_t(dims.y), uint32_t(dims.z)},
                                  VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, VK_IMAGE_ASPECT_COLOR_BIT});
    vk::imageBarrier(cmd, classified.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    preclassifyKernel.dispatch(cmd,
                               {vk::DescriptorRef::sampledImage(texture->image.view(), nearest.handle()),
                                vk::DescriptorRef::sampledImage(tfTable.view(), nearest.handle()),
                                vk::DescriptorRef::storageImage(classified.view())},
                               &valueMap, uint32_t((dims.x + 3) / 4), uint32_t((dims.y + 3) / 4), uint32_t((dims.z + 3) / 4));
  }
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  built = std::move(key);
}

void VolumeRenderer::Impl::fillUniforms(const geometry::RayGrid& g, const VolumeRenderSettings& s, int width,
                                         int height, gpu::VolumeRenderUniforms& u) const {
  const vk::VolumeTexture& tex = *texture;
  const TransferFunction& tf = *classifiedTf;  // recordPreparation built it
  const Mat4 voxelFromWorld = glm::inverse(vk::textureFromVoxel(tex.dims)) * tex.textureFromWorld;
  u.origin00 = v4(g.origin00, g.nearMm);
  u.originDi = v4(g.originDi);
  u.originDj = v4(g.originDj);
  u.direction00 = v4(g.direction00);
  u.directionDi = v4(g.directionDi);
  u.directionDj = v4(g.directionDj);
  u.voxelFromWorld = m4(voxelFromWorld);
  u.worldGradientFromVoxelGradient = m4(Mat4(glm::transpose(Mat3(voxelFromWorld))));
  u.dims = v4(double(tex.dims.x), double(tex.dims.y), double(tex.dims.z), s.stepMm);
  u.valueMap = v4(tex.valueScale, tex.valueOffset, tf.valueMin(), 1.0 / (tf.valueMax() - tf.valueMin()));
  u.window = v4(s.windowLow, 1.0 / (s.windowHigh - s.windowLow), s.missValue, s.cvpThreshold);
  u.shading = v4(s.shade.ambient, s.shade.diffuse, s.shade.specular, s.shade.shininess);
  u.shading2 = v4(s.shade.minGradientPerMm, s.depthShading, s.depthNearMm, s.depthFarMm);
  u.background = v4(s.background[0], s.background[1], s.background[2], s.earlyTerminationTransmittance);
  u.xray = v4(s.attenuation.muPerValue, s.attenuation.muOffset, s.stepMm, s.isoValue);
  u.surface = v4(s.surfaceRgb[0], s.surfaceRgb[1], s.surfaceRgb[2], double(s.bisectionSteps));
  double gradientMax = 1.0;
  if (!s.gradientOpacity.empty()) gradientMax = std::max(s.gradientOpacity.back().gradientPerMm, 1e-12);
  const TransferWidgets& w = s.widgets;
  u.gradientTf = v4(1.0 / gradientMax, w.valueMin(), 1.0 / (w.valueMax() - w.valueMin()), 1.0 / w.gradientMax());
  for (size_t i = 0; i < s.clipPlanes.size(); ++i) u.clipPlanes[i] = v4(s.clipPlanes[i].normal, s.clipPlanes[i].offset);
  u.lattice = v4(s.stepMm, s.adaptive.fullResolutionMm, s.adaptive.maxStepMm, s.adaptive.opacityCorrection ? 1.0 : 0.0);
  u.counts = {int32_t(s.clipPlanes.size()), width, height, 0};
  const Dims3 b = grid->brickCount();
  u.bricks = {int32_t(b.x), int32_t(b.y), int32_t(b.z), 0};
  const bool refine = s.mode == CompositeMode::Iso && s.isoRefineStepMm > 0.0;
  const double covered = s.interpolation == Interpolation::Linear ? 0.0 : s.interpolation == Interpolation::Nearest ? 1.0 : 2.0;
  u.iso = v4(refine ? s.isoRefineStepMm : 0.0, covered, 0.0, 0.0);
}

// Records what the volume and the settings need before any frame can use them: the grid's
// ranges (new volume), the classification resources, the grid's visibility for the mode.
bool VolumeRenderer::Impl::recordPreparation(VkCommandBuffer cmd, const VolumeRenderSettings& s, bool& rebuilt) {
  bool gridChanged = false;
  if (gridNeedsBuild) {
    grid->recordBuild(cmd, *texture);
    gridNeedsBuild = false;
    gridChanged = true;
  }
  rebuilt = false;
  if (s.mode == CompositeMode::Dvr || !built) prepareClassification(cmd, s, rebuilt);
  if (s.mode == CompositeMode::Iso && s.isoRefineStepMm > 0.0 && !grid->hasSurfaceBound()) grid->recordSurfaceBound(cmd, *texture);
  const BrickCriterion criterion = criterionOf(s, *classifiedTf);
  if (!gridCriterion || !(*gridCriterion == criterion)) {
    grid->recordClassify(cmd, criterion);
    gridCriterion = criterion;
    gridChanged = true;
  }
  return gridChanged;
}

void VolumeRenderer::Impl::recordRaycast(VkCommandBuffer cmd, const geometry::RayGrid& rays, const VolumeRenderSettings& s,
                                         RenderTarget& target) {
  const VariantKey key = variantOf(s);
  auto* u = uniforms.as<gpu::VolumeRenderUniforms>();
  *u = {};
  fillUniforms(rays, s, target.width(), target.height(), *u);
  uniforms.flush();
  const bool preint = s.mode == CompositeMode::Dvr && s.classification == Classification::Preintegrated;
  const bool pre = s.mode == CompositeMode::Dvr && s.classification == Classification::Pre;
  const VkImageView auxView = preint ? preintegrated.view() : gradientTable.view();
  const VkImageLayout auxLayout = preint ? VK_IMAGE_LAYOUT_GENERAL : VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  const VkImageView classifiedView = pre ? classified.view() : texture->image.view();
  const VkImageLayout classifiedLayout = pre ? VK_IMAGE_LAYOUT_GENERAL : VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  const uint32_t groupsX = uint32_t((target.width() + AF_IMAGE_GROUP_SIZE - 1) / AF_IMAGE_GROUP_SIZE);
  const uint32_t groupsY = uint32_t((target.height() + AF_IMAGE_GROUP_SIZE - 1) / AF_IMAGE_GROUP_SIZE);
  target.recordBeginWrite(cmd);
  kernels.at(key).dispatch(cmd,
                           {vk::DescriptorRef::sampledImage(texture->image.view(), linear.handle()),
                            vk::DescriptorRef::sampledImage(tfTable.view(), nearest.handle()),
                            vk::DescriptorRef::sampledImage(auxView, linear.handle(), auxLayout),
                            vk::DescriptorRef::sampledImage(classifiedView, linear.handle(), classifiedLayout),
                            vk::DescriptorRef::storageBuffer(grid->buffer()),
                            vk::DescriptorRef::storageImage(target.image().view()),
                            vk::DescriptorRef::storageBuffer(groupStats), vk::DescriptorRef::uniformBuffer(uniforms),
                            vk::DescriptorRef::sampledImage(widgetTable.view(), linear.handle()),
                            // Read only by iso with refinement; otherwise any buffer fills the binding.
                            vk::DescriptorRef::storageBuffer(grid->hasSurfaceBound() ? grid->surfaceBound() : grid->buffer())},
                           nullptr, groupsX, groupsY);
  target.recordEndWrite(cmd);
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
}

Result<VolumeFrame> VolumeRenderer::render(const geometry::Camera& camera, const VolumeRenderSettings& s,
                                            RenderTarget& target, bool readBack, const geometry::PixelRegion* region) {
  Impl& m = *impl_;
  const auto start = std::chrono::steady_clock::now();
  if (!m.texture) return makeError(ErrorCode::InvalidArgument, "volume rendering needs a volume (setVolume)");
  AF_TRY(validateRenderSettings(s));
  if (s.clipPlanes.size() > 6) return makeError(ErrorCode::InvalidArgument, "at most 6 clip planes");
  if (s.classification == Classification::Pre && s.interpolation == Interpolation::Cubic && s.mode == CompositeMode::Dvr)
    return makeError(ErrorCode::InvalidArgument, "pre-classification interpolates the classified voxels: use nearest or linear");
  if (s.adaptive.enabled && camera.orthographic())
    return makeError(ErrorCode::InvalidArgument, "adaptive sampling grows with the distance from an eye: it needs a perspective camera");
  const bool slicing = s.method == RenderMethod::Slicing;
  if (slicing && region) return makeError(ErrorCode::InvalidArgument, "texture slicing draws the whole view (no region)");
  const bool boundMode = s.mode == CompositeMode::Mip || s.mode == CompositeMode::MinIp || s.mode == CompositeMode::Cvp;
  const bool adaptiveBound = s.adaptiveResultBound && s.emptySpaceSkipping && boundMode;
  using Phase = Impl::BoundChoice::Phase;
  if (adaptiveBound && m.bound.mode != s.mode) m.bound = {Phase::ProbeWith, s.mode};
  const bool boundPaused = adaptiveBound && (m.bound.phase == Phase::ProbeWithout ||
                                             (m.bound.phase == Phase::Hold && !m.bound.useBound));
  std::optional<VolumeRenderSettings> unbounded;  // a copy only on the frames that run without the bound
  if (boundPaused) {
    unbounded.emplace(s);
    unbounded->emptySpaceSkipping = false;
  }
  const VolumeRenderSettings& run = boundPaused ? *unbounded : s;
  if (!slicing) AF_TRY(m.ensureKernel(variantOf(run)));
  VolumeFrame out;
  try {
    VkCommandBuffer cmd = m.frame.begin();
    const VkDeviceSize statsBytes = VkDeviceSize(target.width()) * target.height() * 8;
    if (!slicing && m.groupStats.size() < statsBytes) {
      m.frame.retire(std::move(m.groupStats));
      m.groupStats = vk::Buffer(*m.ctx, statsBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Readback);
    }
    m.queries.resetQueries(cmd);
    m.queries.write(cmd, 0, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
    bool rebuilt = false;
    if (m.recordPreparation(cmd, s, rebuilt) && slicing) {
      // The slicer culls slices on the CPU by the grid's visible bricks: finish this frame first.
      m.frame.submit();
      m.frame.wait();
      cmd = m.frame.begin();
      m.queries.resetQueries(cmd);
      m.queries.write(cmd, 0, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
    }
    m.queries.write(cmd, 1, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
    if (slicing) {
      AF_ASSIGN(out.stats.slicesDrawn, m.recordSlices(cmd, camera, s, target));
      if (out.stats.slicesDrawn == 0) {  // nothing visible: the background, alpha 0
        target.recordBeginWrite(cmd);
        const VkClearColorValue clear{{float(s.background[0]), float(s.background[1]), float(s.background[2]), 0.0f}};
        const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vk::imageBarrier(cmd, target.image().handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL,
                         VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_NONE,
                         VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
        vkCmdClearColorImage(cmd, target.image().handle(), VK_IMAGE_LAYOUT_GENERAL, &clear, 1, &all);
        vk::imageBarrier(cmd, target.image().handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL,
                         VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
      }
    } else {
      const geometry::RayGrid rays = region ? geometry::resampleRayGrid(camera.rayGrid(), *region, target.width(), target.height())
                                            : camera.rayGridForTarget(target.width(), target.height());
      m.recordRaycast(cmd, rays, run, target);
    }
    m.queries.write(cmd, 2, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
    if (readBack) target.recordReadback(cmd);
    m.frame.submit();
    m.frame.wait();

    m.queries.fetchAll();
    out.stats.prepareGpuMs = m.queries.elapsedMs(0, 1);
    out.stats.gpuMs = m.queries.elapsedMs(1, 2);
    out.stats.classificationRebuilt = rebuilt;
    if (!slicing) {
      m.groupStats.invalidate();
      const uint32_t* counts = m.groupStats.as<uint32_t>();
      const size_t rays = size_t(target.width()) * target.height();
      size_t cut = 0;
      for (size_t g = 0; g < rays; ++g) {
        cut += (counts[2 * g] & AF_RAY_CUT_FLAG) != 0;
        out.stats.samplesTaken += counts[2 * g] & ~AF_RAY_CUT_FLAG;
        out.stats.samplesSkipped += counts[2 * g + 1];
      }
      if (cut > 0) {
        // A ray of more loop passes than the device runs (lavapipe: raycast.comp) would be
        // composited short: no image rather than a wrong one.
        // Each sample may carry the mode's own loops: the step that fits leaves half the limit.
        const double chordMm = gridDiagonalMm(m.dims, Mat3(m.worldFromVoxel));
        const int limit = m.ctx->shaderLoopLimit();
        std::ostringstream msg;
        msg << "volume rendering: " << cut << " of " << rays << " rays were cut short: ";
        if (limit > 0)
          msg << "this device ends a shader's loops after " << limit << " iterations (lavapipe), and at a step of "
              << run.stepMm << " mm a ray across this volume takes up to " << std::llround(raySamples(chordMm, run.stepMm))
              << " samples (each with the mode's own loops): use a step of at least " << smallestStepMm(chordMm, 0.5 * limit)
              << " mm";
        else
          msg << "the device ended the shader's loops before the rays were done: use a larger step than " << run.stepMm << " mm";
        return makeError(ErrorCode::InvalidArgument, msg.str());
      }
      out.stats.resultBoundPaused = boundPaused;
      if (adaptiveBound) {
        Impl::BoundChoice& b = m.bound;
        if (b.phase == Phase::ProbeWith) {
          b.withMs = out.stats.gpuMs;
          b.phase = Phase::ProbeWithout;
        } else if (b.phase == Phase::ProbeWithout) {
          b.useBound = b.withMs < kResultBoundKeepRatio * out.stats.gpuMs;
          b.holdLeft = kResultBoundHoldFrames;
          b.phase = Phase::Hold;
        } else if (--b.holdLeft <= 0) {
          b.phase = Phase::ProbeWith;
        }
      }
    }
    if (readBack) out.rgba = target.readback();
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("volume rendering failed: ") + e.what());
  }
  out.stats.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Result<VolumeFrame> VolumeRenderer::renderImage(const geometry::Camera& camera, const VolumeRenderSettings& s,
                                                 int width, int height) {
  AF_ASSIGN(RenderTarget target, RenderTarget::create(*impl_->ctx, width, height));
  auto frame = render(camera, s, target, true);
  impl_->frame.retire(std::move(target));
  return frame;
}

void setDepthRangeFromVolume(const Volume& volume, const geometry::Camera& camera, VolumeRenderSettings& s) {
  Vec3 lo, hi;
  volume.worldBounds(lo, hi);
  const Vec3 centre = 0.5 * (lo + hi);
  const double radius = 0.5 * glm::length(hi - lo);
  const double depth = glm::dot(centre - camera.viewPoint(), camera.forward());
  s.depthNearMm = depth - radius;
  s.depthFarMm = depth + radius;
}

}  // namespace af::render

// DVR by view-aligned texture slicing (shaders/volume/slice_volume.*): planes perpendicular to
// the camera's view direction at depths k h from its view point, clipped to the volume, the clip
// planes and the box of the bricks the transfer function makes visible (the empty-space grid),
// drawn back to front with the over operator into the render target by dynamic rendering.
#include <algorithm>
#include <cstring>
#include <limits>

#include "render/slab_slices.h"
#include "render/volume/volume_renderer_impl.h"
#include "shared/volume_slicing.h"
#include "vk/context.h"
#include "vk/vk_check.h"
#include "volume/slice_volume.frag.h"
#include "volume/slice_volume.vert.h"

namespace af::render {

using namespace volume_detail;

namespace {

// World half-spaces of the voxel-frame box [lo, hi] (voxel coordinates).
std::vector<HalfSpace> voxelBoxHalfSpaces(const Mat4& worldFromVoxel, const Vec3& lo, const Vec3& hi) {
  const Mat4 voxelFromWorld = glm::inverse(worldFromVoxel);
  std::vector<HalfSpace> h;
  for (int a = 0; a < 3; ++a) {
    const Vec3 row(voxelFromWorld[0][a], voxelFromWorld[1][a], voxelFromWorld[2][a]);
    const double t = voxelFromWorld[3][a], len = glm::length(row);
    h.push_back({row / len, (hi[a] - t) / len});
    h.push_back({-row / len, (t - lo[a]) / len});
  }
  return h;
}

}  // namespace

Result<int> VolumeRenderer::Impl::recordSlices(VkCommandBuffer cmd, const geometry::Camera& camera,
                                               const VolumeRenderSettings& s, RenderTarget& target) {
  const SliceVariantKey key{int(s.classification), int(s.interpolation), s.shading ? 1 : 0};
  if (!slicePipelines.count(key)) {
    if (!ctx->supportsFormatFeature(kRenderTargetFormat, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT))
      return makeError(ErrorCode::DeviceUnavailable, ctx->deviceName() + " cannot blend into RGBA32F targets (texture slicing)");
    try {
      vk::GraphicsPipelineDesc d;
      d.name = "slice_volume";
      d.vertexSpirv = k_slice_volume_vert_spv;
      d.vertexBytes = sizeof(k_slice_volume_vert_spv);
      d.fragmentSpirv = k_slice_volume_frag_spv;
      d.fragmentBytes = sizeof(k_slice_volume_frag_spv);
      d.vertexStride = sizeof(glm::vec3);
      d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
      d.blend = vk::BlendMode::PremultipliedOver;
      d.bindings = {vk::BindingType::UniformBuffer, vk::BindingType::CombinedImageSampler,
                    vk::BindingType::CombinedImageSampler, vk::BindingType::CombinedImageSampler};
      d.specialization = {uint32_t(std::get<0>(key)), uint32_t(std::get<1>(key)), uint32_t(std::get<2>(key))};
      slicePipelines.emplace(key, vk::GraphicsPipeline(*ctx, d, std::vector<VkFormat>{kRenderTargetFormat}));
    } catch (const vk::VulkanError& e) {
      return makeError(ErrorCode::DeviceLost, std::string("creating the slicing pipeline failed: ") + e.what());
    }
  }

  // The region: the grid's outer faces, the clip planes, and the voxel box of the visible bricks
  // (the grid as of the last finished frame; render() finishes a frame that rebuilt it first).
  std::vector<HalfSpace> region = gridHalfSpaces(dims, worldFromVoxel);
  region.insert(region.end(), s.clipPlanes.begin(), s.clipPlanes.end());
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  const std::vector<BrickRecord> bricks = grid->read();
  const Dims3 n = grid->brickCount();
  for (int64_t z = 0; z < n.z; ++z)
    for (int64_t y = 0; y < n.y; ++y)
      for (int64_t x = 0; x < n.x; ++x)
        if (bricks[size_t(x + n.x * (y + n.y * z))].visible > 0.5f) {
          const Vec3 b{double(x), double(y), double(z)};
          lo = glm::min(lo, b * double(AF_BRICK_SIZE) - 0.5);
          hi = glm::max(hi, (b + 1.0) * double(AF_BRICK_SIZE) - 0.5);
        }
  if (!(lo.x <= hi.x)) return 0;  // nothing visible: the target keeps the background
  // One step more around the box, so a pre-integrated segment from a hidden sample into it
  // keeps its front slice, as in the ray caster.
  const Vec3 spacing = glm::max(Vec3(glm::length(Vec3(worldFromVoxel[0])), glm::length(Vec3(worldFromVoxel[1])),
                                     glm::length(Vec3(worldFromVoxel[2]))),
                                Vec3(1e-9));
  const Vec3 pad = s.stepMm / spacing + 1.0;
  for (const HalfSpace& h : voxelBoxHalfSpaces(worldFromVoxel, lo - pad, hi + pad)) region.push_back(h);

  const Vec3 eye = camera.viewPoint(), f = camera.forward();
  double depthMin = std::numeric_limits<double>::infinity(), depthMax = -depthMin;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
    const double d = glm::dot(transformPoint(worldFromVoxel, corner) - eye, f);
    depthMin = std::min(depthMin, d);
    depthMax = std::max(depthMax, d);
  }
  const double nearMm = camera.orthographic() ? 0.0 : camera.rayGrid().nearMm;
  depthMin = std::max(depthMin, nearMm);
  if (depthMax <= depthMin) return 0;
  SliceGeometry slices;
  if (s.adaptive.enabled) {  // planes at the adaptive lattice's depths (render/volume/ray_lattice.h)
    const RayLattice lattice(s.stepMm, s.adaptive);
    int64_t k0 = 0, k1 = -1;
    lattice.range(depthMin, depthMax, k0, k1);
    std::vector<double> depths;
    for (int64_t k = k1; k >= k0; --k) depths.push_back(lattice.position(k));
    slices = buildSlicesAtDepths(region, eye, f, depths);
  } else {
    slices = buildSlabSlices(region, eye, f, s.stepMm, depthMin, depthMax);
  }
  if (slices.trianglesMm.empty()) return 0;

  const size_t vertexBytes = slices.trianglesMm.size() * sizeof(glm::vec3);
  if (sliceVertices.size() < vertexBytes) {
    frame.retire(std::move(sliceVertices));
    sliceVertices = vk::Buffer(*ctx, vertexBytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, vk::MemoryUse::Upload);
  }
  std::memcpy(sliceVertices.mapped(), slices.trianglesMm.data(), vertexBytes);
  sliceVertices.flush();

  gpu::VolumeSliceUniforms u{};
  const double farMm = depthMax + 1.0;
  u.clipFromWorld = m4(camera.clipFromWorld(std::max(nearMm, 1e-3), farMm));
  const Mat4 voxelFromWorld = glm::inverse(worldFromVoxel);
  u.voxelFromWorld = m4(voxelFromWorld);
  u.worldGradientFromVoxelGradient = m4(Mat4(glm::transpose(Mat3(voxelFromWorld))));
  u.eye = v4(eye, camera.orthographic() ? 1.0 : 0.0);
  u.forward = v4(f, s.stepMm);
  u.dims = v4(double(dims.x), double(dims.y), double(dims.z), s.stepMm);
  const TransferFunction& tf = s.transferFunction;
  u.valueMap = v4(texture->valueScale, texture->valueOffset, tf.valueMin(), 1.0 / (tf.valueMax() - tf.valueMin()));
  u.shading = v4(s.shade.ambient, s.shade.diffuse, s.shade.specular, s.shade.shininess);
  u.shading2 = v4(s.shade.minGradientPerMm, s.depthShading, s.depthNearMm, s.depthFarMm);
  u.lattice = v4(s.stepMm, s.adaptive.enabled ? s.adaptive.fullResolutionMm : 0.0, s.adaptive.maxStepMm,
                 s.adaptive.opacityCorrection ? 1.0 : 0.0);
  if (sliceUniforms.size() == 0)
    sliceUniforms = vk::Buffer(*ctx, sizeof(u), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUse::Upload);
  std::memcpy(sliceUniforms.mapped(), &u, sizeof(u));
  sliceUniforms.flush();

  target.recordBeginColorWrite(cmd);
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = target.image().view();
  color.imageLayout = VK_IMAGE_LAYOUT_GENERAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  // Premultiplied over, back to front, onto (background, alpha 0): the result is C + T background.
  color.clearValue.color = {{float(s.background[0]), float(s.background[1]), float(s.background[2]), 0.0f}};
  VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
  rendering.renderArea = {{0, 0}, {uint32_t(target.width()), uint32_t(target.height())}};
  rendering.layerCount = 1;
  rendering.colorAttachmentCount = 1;
  rendering.pColorAttachments = &color;
  vkCmdBeginRendering(cmd, &rendering);
  vk::setViewport(cmd, uint32_t(target.width()), uint32_t(target.height()));
  const bool preint = s.classification == Classification::Preintegrated;
  slicePipelines.at(key).bind(cmd,
                              {vk::DescriptorRef::uniformBuffer(sliceUniforms),
                               vk::DescriptorRef::sampledImage(texture->image.view(), linear.handle()),
                               vk::DescriptorRef::sampledImage(tfTable.view(), nearest.handle()),
                               vk::DescriptorRef::sampledImage(preint ? preintegrated.view() : tfTable.view(), linear.handle(),
                                                               preint ? VK_IMAGE_LAYOUT_GENERAL
                                                                      : VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL)},
                              nullptr);
  const VkDeviceSize offset = 0;
  const VkBuffer vb = sliceVertices.handle();
  vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
  vkCmdDraw(cmd, uint32_t(slices.trianglesMm.size()), 1, 0, 0);
  vkCmdEndRendering(cmd);
  target.recordEndColorWrite(cmd);
  return int(slices.sliceDepthsMm.size());
}

}  // namespace af::render

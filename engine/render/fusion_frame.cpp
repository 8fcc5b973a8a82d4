// FusionRenderer: the per-frame path (record, submit, read back) and the test readbacks.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/gtc/packing.hpp>

#include "render/fusion_impl.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::render {

using namespace fusion_detail;

namespace {
Status validateBlend(const FluoroBlendSettings& b) {
  if (!(b.temporalWeight > 0.0 && b.temporalWeight <= 1.0))
    return makeError(ErrorCode::InvalidArgument, "temporal filter weight must be in (0, 1]");
  AF_TRY(checkRange(b.sharpenAmount, kSharpenAmountRange, "sharpening amount"));
  for (const RegionBlend& r : b.regions) {
    AF_TRY(checkRange(r.layerWeight, kRegionBlendWeightRange, "region layer weight"));
    AF_TRY(checkRange(r.fluoroWeight, kRegionBlendWeightRange, "region fluoroscopy weight"));
  }
  AF_TRY(checkEachInRange(b.tint.data(), 3, kFluoroTintRange, "fluoroscopy tint"));
  return {};
}
}  // namespace

void FusionRenderer::Impl::recordLayers(VkCommandBuffer cmd, uint32_t sliceVertexCount) {
  // Subpass 0: the vessel mesh.
  if (mesh) {
    pipelines.mesh.bind(cmd, {vk::DescriptorRef::uniformBuffer(uniforms)}, nullptr);
    vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, uint32_t(FusionRegion::Vessel));
    vkCmdSetCullMode(cmd, mesh->closedOutward ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE);
    vkCmdSetFrontFace(cmd, meshFrontFace);
    const VkDeviceSize offset = 0;
    const VkBuffer vb = mesh->vertices.handle();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
    vkCmdBindIndexBuffer(cmd, mesh->indices.handle(), 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, mesh->indexCount, 1, 0, 0, 0);
  }
  queries.write(cmd, kTsMesh, VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT);
  vkCmdNextSubpass(cmd, VK_SUBPASS_CONTENTS_INLINE);
  // Subpass 1: the slab, all slices in one draw (primitive order = back-to-front blend order).
  if (soft && sliceVertexCount > 0) {
    (soft->preintegrated ? pipelines.slicePreintegrated : pipelines.slice).bind(cmd,
                         {vk::DescriptorRef::uniformBuffer(uniforms),
                          vk::DescriptorRef::sampledImage(soft->texture.image.view(), linear.handle()),
                          vk::DescriptorRef::sampledImage(soft->tfTable.view(), linear.handle())},
                         nullptr);
    vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, uint32_t(FusionRegion::Slab));
    const VkDeviceSize offset = 0;
    const VkBuffer vb = sliceVertices.handle();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
    vkCmdDraw(cmd, sliceVertexCount, 1, 0, 0);
  }
  queries.write(cmd, kTsSlab, VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT);
  vkCmdNextSubpass(cmd, VK_SUBPASS_CONTENTS_INLINE);
}

void FusionRenderer::Impl::recordBlend(VkCommandBuffer cmd) {
  // One full-screen triangle: every pixel is processed and blended exactly once.
  pipelines.blend.bind(cmd,
                       {vk::DescriptorRef::uniformBuffer(uniforms), vk::DescriptorRef::inputAttachment(targets.layer.view()),
                        vk::DescriptorRef::inputAttachment(targets.depthStencil.stencilView(),
                                                           VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL),
                        vk::DescriptorRef::storageBuffer(raw), vk::DescriptorRef::storageBuffer(history)},
                       nullptr);
  vkCmdDraw(cmd, 3, 1, 0, 0);
}

Result<FusionFrame> FusionRenderer::render(const geometry::CarmGeometry& geometry, const Image* fluoroFrame,
                                           const FluoroBlendSettings& blend, bool layersDirty, bool resetTemporal) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  AF_TRY(validateBlend(blend));
  if (geometry.widthPx != int(m.targets.width) || geometry.heightPx != int(m.targets.height))
    return makeError(ErrorCode::InvalidArgument, "C-arm detector is " + std::to_string(geometry.widthPx) + " x " +
                                                     std::to_string(geometry.heightPx) + " px, the renderer " +
                                                     std::to_string(m.targets.width) + " x " + std::to_string(m.targets.height));
  if (!allFinite(geometry.clipFromWorld)) return makeError(ErrorCode::InvalidArgument, "C-arm matrices are not finite");
  if (fluoroFrame) {
    if (fluoroFrame->width != int(m.targets.width) || fluoroFrame->height != int(m.targets.height) ||
        fluoroFrame->channels != 1)
      return makeError(ErrorCode::InvalidArgument, "fluoroscopy frame must be one channel of the detector's size");
    std::memcpy(m.raw.mapped(), fluoroFrame->pixels.data(), m.pixelCount() * sizeof(float));
  }
  const bool renderLayers = layersDirty || !m.haveLayer;
  FusionTimings timings;
  timings.layersRendered = renderLayers;
  uint32_t sliceVertexCount = 0;
  try {
    if (renderLayers) m.meshFrontFace = frontFaceTowardsSource(geometry);
    if (renderLayers && m.soft) {
      const SliceGeometry slices = m.buildSlices(geometry);
      timings.slicesDrawn = int(slices.sliceDepthsMm.size());
      timings.slicesCulled = slices.culledSlices;
      const size_t bytes = slices.trianglesMm.size() * sizeof(glm::vec3);
      if (bytes > m.sliceVertices.size())  // the previous frame's fence has signalled: safe to replace
        m.sliceVertices = vk::Buffer(*m.ctx, std::max<size_t>(bytes * 2, 1 << 16), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                                     vk::MemoryUse::Upload);
      if (bytes) std::memcpy(m.sliceVertices.mapped(), slices.trianglesMm.data(), bytes);
      sliceVertexCount = uint32_t(slices.trianglesMm.size());
    }
    // The filter advances once per new image (and starts from the first one).
    const bool advanceFilter = fluoroFrame != nullptr || !m.stateValid;
    const bool resetFilter = resetTemporal || !m.stateValid;
    gpu::FusionUniforms u{};
    m.fillUniforms(geometry, blend, advanceFilter, resetFilter, u);
    std::memcpy(m.uniforms.mapped(), &u, sizeof(u));

    const VkCommandBuffer cmd = m.commands.begin();
    m.queries.resetQueries(cmd);
    // The previous frame's reads and writes of the filter history precede this frame's.
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
                          VK_ACCESS_2_TRANSFER_READ_BIT,
                      VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    m.queries.write(cmd, kTsStart, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);

    VkClearValue clears[3]{};
    clears[1].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = renderLayers ? m.targets.clearPass.handle() : m.targets.loadPass.handle();
    begin.framebuffer = m.targets.framebuffer.handle();
    begin.renderArea = {{0, 0}, {m.targets.width, m.targets.height}};
    begin.clearValueCount = 3;
    begin.pClearValues = clears;
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    vk::setViewport(cmd, m.targets.width, m.targets.height);
    if (renderLayers) {
      m.recordLayers(cmd, sliceVertexCount);
    } else {  // cached layer: the mesh and slab subpasses stay empty
      m.queries.write(cmd, kTsMesh, VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT);
      vkCmdNextSubpass(cmd, VK_SUBPASS_CONTENTS_INLINE);
      m.queries.write(cmd, kTsSlab, VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT);
      vkCmdNextSubpass(cmd, VK_SUBPASS_CONTENTS_INLINE);
    }
    m.recordBlend(cmd);
    vkCmdEndRenderPass(cmd);
    m.queries.write(cmd, kTsBlend, VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT);
    if (m.readBack) {
      VkBufferImageCopy region{};
      region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.imageExtent = {m.targets.width, m.targets.height, 1};
      vkCmdCopyImageToBuffer(cmd, m.targets.output.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, m.readback.handle(),
                             1, &region);
      vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                        VK_ACCESS_2_HOST_READ_BIT);
    }
    m.queries.write(cmd, kTsCopy, VK_PIPELINE_STAGE_2_COPY_BIT);
    m.commands.submitAndWait();
    m.readback.invalidate();
    m.queries.fetchAll();
    timings.meshMs = m.queries.elapsedMs(kTsStart, kTsMesh);
    timings.slabMs = m.queries.elapsedMs(kTsMesh, kTsSlab);
    timings.blendMs = m.queries.elapsedMs(kTsSlab, kTsBlend);
    timings.copyMs = m.queries.elapsedMs(kTsBlend, kTsCopy);
    timings.gpuTotalMs = m.queries.elapsedMs(kTsStart, kTsCopy);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("fusion frame failed: ") + e.what());
  }
  m.haveLayer = true;
  m.stateValid = true;
  FusionFrame frame;
  timings.cpuTotalMs = millisecondsSince(t0);
  frame.timings = timings;
  if (!m.readBack) return frame;
  const uint8_t* px = m.readback.as<uint8_t>();
  if (m.readBackRgba8) {
    frame.rgba8.assign(px, px + m.pixelCount() * 4);
    timings.cpuTotalMs = millisecondsSince(t0);
    frame.timings = timings;
    return frame;
  }
  frame.rgb = Image(int(m.targets.width), int(m.targets.height), 3);
  float* out = frame.rgb.pixels.data();
  constexpr float kInv255 = 1.0f / 255.0f;
  for (size_t i = 0, n = m.pixelCount(); i < n; ++i, px += 4, out += 3) {
    out[0] = float(px[0]) * kInv255;
    out[1] = float(px[1]) * kInv255;
    out[2] = float(px[2]) * kInv255;
  }
  timings.cpuTotalMs = millisecondsSince(t0);
  frame.timings = timings;
  return frame;
}

Result<vk::Buffer> FusionRenderer::Impl::readAttachment(const vk::Image& image, VkImageAspectFlags aspect,
                                                        VkImageLayout layout, size_t bytesPerPixel) {
  if (!haveLayer) return makeError(ErrorCode::InvalidArgument, "no frame has been rendered yet");
  try {
    vk::Buffer out(*ctx, pixelCount() * bytesPerPixel, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::Readback);
    vk::OneShot once(*ctx);
    const VkImageAspectFlags full = image.desc().aspect;
    const VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT;
    const VkAccessFlags2 access = VK_ACCESS_2_MEMORY_WRITE_BIT | VK_ACCESS_2_MEMORY_READ_BIT;
    vk::imageBarrier(once.cmd(), image.handle(), full, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, stages, access,
                     VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {aspect, 0, 0, 1};
    region.imageExtent = {targets.width, targets.height, 1};
    vkCmdCopyImageToBuffer(once.cmd(), image.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.handle(), 1, &region);
    vk::imageBarrier(once.cmd(), image.handle(), full, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, layout,
                     VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, stages, access);
    vk::memoryBarrier(once.cmd(), VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    once.submitAndWait();
    out.invalidate();
    return out;
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("reading back an attachment failed: ") + e.what());
  }
}

Result<Image> FusionRenderer::readLayer() {
  AF_ASSIGN(vk::Buffer buffer, impl_->readAttachment(impl_->targets.layer, VK_IMAGE_ASPECT_COLOR_BIT,
                                                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, 8));
  Image layer(width(), height(), 4);
  const uint16_t* half = buffer.as<uint16_t>();
  for (size_t i = 0; i < layer.pixels.size(); ++i) layer.pixels[i] = glm::unpackHalf1x16(half[i]);
  return layer;
}

Result<std::vector<uint8_t>> FusionRenderer::readStencil() {
  AF_ASSIGN(vk::Buffer buffer, impl_->readAttachment(impl_->targets.depthStencil, VK_IMAGE_ASPECT_STENCIL_BIT,
                                                      VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, 1));
  const uint8_t* s = buffer.as<uint8_t>();
  return std::vector<uint8_t>(s, s + impl_->pixelCount());
}

Result<Image> FusionRenderer::readProcessedFluoro() {
  Impl& m = *impl_;
  if (!m.stateValid) return makeError(ErrorCode::InvalidArgument, "no fluoroscopy frame has been processed yet");
  try {
    vk::Buffer out(*m.ctx, m.pixelCount() * sizeof(float), VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::Readback);
    vk::OneShot once(*m.ctx);
    vk::memoryBarrier(once.cmd(), VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    const VkBufferCopy region{0, 0, m.pixelCount() * sizeof(float)};
    vkCmdCopyBuffer(once.cmd(), m.history.handle(), out.handle(), 1, &region);
    vk::memoryBarrier(once.cmd(), VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    once.submitAndWait();
    out.invalidate();
    Image image(width(), height());
    const float* history = out.as<float>();
    for (size_t i = 0; i < m.pixelCount(); ++i) image.pixels[i] = std::clamp(history[i], 0.0f, 1.0f);  // as the shader does
    return image;
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("reading the processed frame failed: ") + e.what());
  }
}

}  // namespace af::render

#include "render/fusion_resources.h"

#include "render/fluoro_blend.frag.h"
#include "render/fullscreen.vert.h"
#include "render/mesh.frag.h"
#include "render/mesh.vert.h"
#include "render/slice.frag.h"
#include "render/slice.vert.h"
#include "shared/fusion.h"
#include <algorithm>
#include <cmath>

#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::render {

static_assert(sizeof(gpu::FusionUniforms) == 2 * 64 + 10 * 16, "FusionUniforms must match std140");

namespace {
std::vector<vk::AttachmentDesc> attachments(VkFormat depthFormat, bool load) {
  vk::AttachmentDesc layer{kLayerFormat};
  layer.load = load ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_CLEAR;
  layer.initialLayout = load ? VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_UNDEFINED;
  layer.finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  vk::AttachmentDesc depth{depthFormat};
  depth.depthStencil = true;
  depth.load = depth.stencilLoad = load ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth.store = depth.stencilStore = VK_ATTACHMENT_STORE_OP_STORE;
  depth.initialLayout = load ? VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_UNDEFINED;
  depth.finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  vk::AttachmentDesc output{kOutputFormat};
  output.load = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  output.finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  return {layer, depth, output};
}

std::vector<vk::SubpassDesc> subpasses() {
  vk::SubpassDesc mesh{{0}, {}, 1};
  vk::SubpassDesc slab{{0}, {}, 1};
  // The blend reads the layer colour and the stencil labels (attachment 1's stencil aspect).
  vk::SubpassDesc blend{.colors = {2}, .inputs = {0, 1}, .inputAspects = {0, VK_IMAGE_ASPECT_STENCIL_BIT}};
  return {mesh, slab, blend};
}
}  // namespace

Result<FusionTargets> createFusionTargets(const vk::Context& ctx, uint32_t width, uint32_t height) {
  if (width < 1 || height < 1 || width > ctx.limits().maxFramebufferWidth || height > ctx.limits().maxFramebufferHeight)
    return makeError(ErrorCode::InvalidArgument, "fusion image size " + std::to_string(width) + " x " +
                                                     std::to_string(height) + " is outside the device's limits");
  FusionTargets t;
  t.width = width;
  t.height = height;
  if (!ctx.supportsFormatFeature(t.depthFormat, VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT))
    t.depthFormat = VK_FORMAT_D24_UNORM_S8_UINT;
  if (!ctx.supportsFormatFeature(t.depthFormat, VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT))
    return makeError(ErrorCode::DeviceUnavailable, "no depth-stencil format with 8-bit stencil");
  if (!ctx.supportsFormatFeature(kLayerFormat, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT))
    return makeError(ErrorCode::DeviceUnavailable, "RGBA16F colour attachments cannot blend on this device");
  const VkExtent3D extent{width, height, 1};
  try {
    t.layer = vk::Image(ctx, {VK_IMAGE_TYPE_2D, kLayerFormat, extent,
                              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_INPUT_ATTACHMENT_BIT |
                                  VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                              VK_IMAGE_ASPECT_COLOR_BIT});
    t.depthStencil = vk::Image(ctx, {VK_IMAGE_TYPE_2D, t.depthFormat, extent,
                                     VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_INPUT_ATTACHMENT_BIT |
                                         VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                     VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT});
    t.output = vk::Image(ctx, {VK_IMAGE_TYPE_2D, kOutputFormat, extent,
                               VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                               VK_IMAGE_ASPECT_COLOR_BIT});
    t.clearPass = vk::RenderPass(ctx, attachments(t.depthFormat, false), subpasses());
    t.loadPass = vk::RenderPass(ctx, attachments(t.depthFormat, true), subpasses());
    t.framebuffer = vk::Framebuffer(ctx, t.clearPass, {t.layer.view(), t.depthStencil.view(), t.output.view()},
                                    width, height);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the fusion targets failed: ") + e.what());
  }
  return t;
}

vk::GraphicsPipeline createMeshPipeline(const vk::Context& ctx, const vk::RenderPass& pass) {
  vk::GraphicsPipelineDesc d;
  d.name = "fusion mesh";
  d.vertexSpirv = k_mesh_vert_spv;
  d.vertexBytes = sizeof(k_mesh_vert_spv);
  d.fragmentSpirv = k_mesh_frag_spv;
  d.fragmentBytes = sizeof(k_mesh_frag_spv);
  d.vertexStride = 6 * sizeof(float);
  d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, VK_FORMAT_R32G32B32_SFLOAT, 3 * sizeof(float)}};
  d.depthTest = d.depthWrite = true;
  d.dynamicCulling = true;  // back faces of a closed, outward mesh are culled (fusion_frame.cpp)
  d.stencilTest = true;
  d.stencil = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_ALWAYS, 0xff, 0xff, 1};
  d.bindings = {vk::BindingType::UniformBuffer};
  return vk::GraphicsPipeline(ctx, d, pass, 0);
}

vk::GraphicsPipeline createSlicePipeline(const vk::Context& ctx, const vk::RenderPass& pass, bool preintegrated) {
  vk::GraphicsPipelineDesc d;
  d.name = preintegrated ? "fusion slab slices (pre-integrated)" : "fusion slab slices";
  d.specialization = {preintegrated ? 1u : 0u};
  d.vertexSpirv = k_slice_vert_spv;
  d.vertexBytes = sizeof(k_slice_vert_spv);
  d.fragmentSpirv = k_slice_frag_spv;
  d.fragmentBytes = sizeof(k_slice_frag_spv);
  d.vertexStride = 3 * sizeof(float);
  d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
  d.depthTest = true;  // samples behind the mesh leave the framebuffer (the mesh colour) unchanged
  d.depthWrite = false;
  d.stencilTest = true;  // S2 where a sample survives the depth test and is not discarded (alpha > 0)
  d.stencil = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_ALWAYS, 0xff, 0xff, 2};
  d.blend = vk::BlendMode::PremultipliedOver;
  d.bindings = {vk::BindingType::UniformBuffer, vk::BindingType::CombinedImageSampler,
                vk::BindingType::CombinedImageSampler};
  return vk::GraphicsPipeline(ctx, d, pass, 1);
}

vk::GraphicsPipeline createBlendPipeline(const vk::Context& ctx, const vk::RenderPass& pass) {
  vk::GraphicsPipelineDesc d;
  d.name = "fusion fluoroscopy blend";
  d.vertexSpirv = k_fullscreen_vert_spv;
  d.vertexBytes = sizeof(k_fullscreen_vert_spv);
  d.fragmentSpirv = k_fluoro_blend_frag_spv;
  d.fragmentBytes = sizeof(k_fluoro_blend_frag_spv);
  d.bindings = {vk::BindingType::UniformBuffer, vk::BindingType::InputAttachment, vk::BindingType::InputAttachment,
                vk::BindingType::StorageBuffer, vk::BindingType::StorageBuffer};
  return vk::GraphicsPipeline(ctx, d, pass, 2);
}

VkFrontFace frontFaceTowardsSource(const geometry::CarmGeometry& g) {
  // A small triangle at the isocenter, facing the source, projected to pixels (= framebuffer
  // coordinates, y down). Vulkan's signed area is a = -1/2 sum(x_i y_i+1 - x_i+1 y_i): a
  // counter-clockwise front face needs a > 0, i.e. a negative shoelace sum.
  const Vec3 towardsSource = glm::normalize(g.sourceWorld - g.isocenterWorld);
  Vec3 t1 = g.detectorUWorld * 10.0, t2 = g.detectorVWorld * 10.0;
  if (glm::dot(glm::cross(t1, t2), towardsSource) < 0.0) std::swap(t1, t2);
  const Vec2 q0 = geometry::project(g, g.isocenterWorld).pixel;
  const Vec2 q1 = geometry::project(g, g.isocenterWorld + t1).pixel;
  const Vec2 q2 = geometry::project(g, g.isocenterWorld + t2).pixel;
  const double shoelace = (q1.x - q0.x) * (q2.y - q0.y) - (q1.y - q0.y) * (q2.x - q0.x);
  return shoelace < 0.0 ? VK_FRONT_FACE_COUNTER_CLOCKWISE : VK_FRONT_FACE_CLOCKWISE;
}


}  // namespace af::render

// Internal to the fusion renderer: the attachments, the two compatible render passes (clear and
// load), the pipelines and the per-frame buffers. Kept apart from the per-frame logic.
#pragma once

#include <optional>

#include "geometry/carm_geometry.h"
#include "render/slab_slices.h"
#include "render/table_texture.h"
#include "render/transfer_function.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/graphics_pipeline.h"
#include "vk/image.h"
#include "vk/kernel.h"
#include "vk/render_pass.h"
#include "vk/volume_texture.h"

namespace af::render {

constexpr VkFormat kLayerFormat = VK_FORMAT_R16G16B16A16_SFLOAT;  // premultiplied layer colour
constexpr VkFormat kOutputFormat = VK_FORMAT_R8G8B8A8_UNORM;

enum TimestampSlot : uint32_t { kTsStart, kTsMesh, kTsSlab, kTsBlend, kTsCopy, kTsCount };

struct FusionTargets {
  uint32_t width = 0, height = 0;
  VkFormat depthFormat = VK_FORMAT_D32_SFLOAT_S8_UINT;
  vk::Image layer, depthStencil, output;
  vk::RenderPass clearPass, loadPass;  // compatible: differ only in load ops and initial layouts
  vk::Framebuffer framebuffer;
};
Result<FusionTargets> createFusionTargets(const vk::Context& ctx, uint32_t width, uint32_t height);

struct MeshLayerGpu {
  vk::Buffer vertices, indices;
  uint32_t indexCount = 0;
  std::array<double, 3> rgb{};
  double ambient = 0.3;
  // Closed, manifold and facing outward: every back face is hidden behind a front face of the
  // same mesh, so back faces are culled (half the triangles never reach the rasterizer).
  bool closedOutward = false;
};

// The Vulkan front-face winding under which a triangle that faces the X-ray source (outward
// normal (b - a) x (c - a) towards it) is front-facing in this C-arm's framebuffer.
VkFrontFace frontFaceTowardsSource(const geometry::CarmGeometry& g);

struct SoftTissueGpu {
  vk::VolumeTexture texture;
  Mat4 movingFromFixed{1.0};
  Mat4 fixedFromVoxel{1.0};
  Dims3 dims;
  double sliceSpacingMm = 0.5;
  bool cull = true;
  bool preintegrated = false;
  Slab slab;
  std::optional<TransferFunction> tf;
  vk::Image tfTable;
  BrickRange bricks;
  std::vector<Vec3> visibleBrickCorners;  // 8 fixed-world corners per brick visible under the TF
  // Fixed-world half-spaces of the 18-DOP (axes and face diagonals of the voxel frame) around
  // those bricks; empty when no brick is visible.
  std::vector<HalfSpace> visibleHull;
};

// Pipelines are created on first use, so an absent layer costs nothing.
struct FusionPipelines {
  vk::GraphicsPipeline mesh, slice, slicePreintegrated;
  vk::GraphicsPipeline blend;
};
vk::GraphicsPipeline createMeshPipeline(const vk::Context& ctx, const vk::RenderPass& pass);
vk::GraphicsPipeline createSlicePipeline(const vk::Context& ctx, const vk::RenderPass& pass, bool preintegrated);
vk::GraphicsPipeline createBlendPipeline(const vk::Context& ctx, const vk::RenderPass& pass);

// The TF table (256 x 1) or the pre-integrated table (256 x 256) as an RGBA32F image in
// SHADER_READ_ONLY_OPTIMAL.

}  // namespace af::render

#include "render/volume/empty_space_grid.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "vk/commands.h"
#include "vk/context.h"
#include "vk/frame_context.h"
#include "vk/vk_check.h"
#include "volume/brick_range.comp.h"
#include "volume/block_range.comp.h"
#include "volume/brick_distance.comp.h"
#include "volume/brick_visibility.comp.h"
#include "volume/block_gradient.comp.h"
#include "volume/surface_bound.comp.h"

namespace af::render {

static_assert(sizeof(BrickRecord) == 16, "BrickRecord must match the std430 GLSL struct Brick");
static_assert(sizeof(SurfaceBoundRecord) == 8, "SurfaceBoundRecord must match the std430 vec2 of raycast.comp");

namespace {
static_assert(AF_BRICK_SIZE % AF_BRICK_MARGIN == 0, "blocks of the margin's size must tile a brick");
static_assert(AF_BRICK_MARGIN >= 2, "the surface bound of a block and its neighbours covers the trilinear support of points within a voxel of it only for blocks of 2 voxels or more");
struct BlockPush {
  int32_t blockCount[4];
};
struct RangePush {
  int32_t brickCount[4];
  int32_t blockCount[4];
  float valueMap[4];
};
struct VisibilityPush {
  float tfMap[4];
  float criterion[4];
};
struct SurfaceBoundPush {
  int32_t blockCount[4];
  float valueMap[4];
};
struct DistancePush {
  int32_t brickCount[4];  // w: axis
  int32_t radius[4];
};

void computeBarrier(VkCommandBuffer cmd) {
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_HOST_READ_BIT);
}
constexpr VkBufferUsageFlags kBrickUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
}  // namespace

Dims3 brickCountFor(const Dims3& d) {
  const int64_t b = AF_BRICK_SIZE;
  return {(d.x + b - 1) / b, (d.y + b - 1) / b, (d.z + b - 1) / b};
}

Dims3 blockCountFor(const Dims3& d) {
  const int64_t b = AF_BRICK_MARGIN;
  return {(d.x + b - 1) / b, (d.y + b - 1) / b, (d.z + b - 1) / b};
}

std::vector<SurfaceBoundRecord> referenceSurfaceBound(const Volume& volume) {
  const Dims3 d = volume.dims(), n = blockCountFor(d);
  std::vector<SurfaceBoundRecord> out(size_t(n.count()));
  for (int64_t bz = 0; bz < n.z; ++bz)
    for (int64_t by = 0; by < n.y; ++by)
      for (int64_t bx = 0; bx < n.x; ++bx) {
        const int64_t b[3] = {bx, by, bz};
        int64_t first[3], last[3];
        for (int a = 0; a < 3; ++a) {
          first[a] = std::max<int64_t>((b[a] - 1) * AF_BRICK_MARGIN, 0);
          last[a] = std::min<int64_t>((b[a] + 2) * AF_BRICK_MARGIN - 1, d[a] - 1);
        }
        double hi = -std::numeric_limits<double>::infinity(), slope = 0.0;
        for (int64_t z = first[2]; z <= last[2]; ++z)
          for (int64_t y = first[1]; y <= last[1]; ++y)
            for (int64_t x = first[0]; x <= last[0]; ++x) {
              const double v = volume.valueAt(x, y, z);
              hi = std::max(hi, v);
              if (x + 1 < d.x) slope = std::max(slope, std::abs(volume.valueAt(x + 1, y, z) - v));
              if (y + 1 < d.y) slope = std::max(slope, std::abs(volume.valueAt(x, y + 1, z) - v));
              if (z + 1 < d.z) slope = std::max(slope, std::abs(volume.valueAt(x, y, z + 1) - v));
            }
        out[size_t(bx + n.x * (by + n.y * bz))] = {float(hi), float(slope)};
      }
  return out;
}

BrickRange coarsenBrickRanges(const std::vector<BrickRecord>& bricks, const Dims3& n, int factor) {
  BrickRange r;
  r.brickSize = AF_BRICK_SIZE * factor;
  r.bricks = {(n.x + factor - 1) / factor, (n.y + factor - 1) / factor, (n.z + factor - 1) / factor};
  r.minValue.assign(size_t(r.bricks.count()), std::numeric_limits<float>::infinity());
  r.maxValue.assign(size_t(r.bricks.count()), -std::numeric_limits<float>::infinity());
  for (int64_t z = 0; z < n.z; ++z)
    for (int64_t y = 0; y < n.y; ++y)
      for (int64_t x = 0; x < n.x; ++x) {
        const BrickRecord& b = bricks[size_t(x + n.x * (y + n.y * z))];
        const size_t c = size_t(x / factor + r.bricks.x * (y / factor + r.bricks.y * (z / factor)));
        r.minValue[c] = std::min(r.minValue[c], b.minValue);
        r.maxValue[c] = std::max(r.maxValue[c], b.maxValue);
      }
  return r;
}

std::vector<BrickRecord> referenceBrickRanges(const Volume& volume) {
  const Dims3 d = volume.dims(), n = brickCountFor(d);
  std::vector<BrickRecord> out(size_t(n.count()));
  for (int64_t bz = 0; bz < n.z; ++bz)
    for (int64_t by = 0; by < n.y; ++by)
      for (int64_t bx = 0; bx < n.x; ++bx) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        const int64_t b[3] = {bx, by, bz};
        int64_t first[3], last[3];
        for (int a = 0; a < 3; ++a) {
          first[a] = std::max<int64_t>(b[a] * AF_BRICK_SIZE - AF_BRICK_MARGIN, 0);
          last[a] = std::min<int64_t>((b[a] + 1) * AF_BRICK_SIZE - 1 + AF_BRICK_MARGIN, d[a] - 1);
        }
        for (int64_t z = first[2]; z <= last[2]; ++z)
          for (int64_t y = first[1]; y <= last[1]; ++y)
            for (int64_t x = first[0]; x <= last[0]; ++x) {
              const double v = volume.valueAt(x, y, z);
              lo = std::min(lo, v);
              hi = std::max(hi, v);
            }
        out[size_t(bx + n.x * (by + n.y * bz))] = {float(lo), float(hi), 1.0f, 0.0f};
      }
  return out;
}

std::vector<float> referenceBrickDistances(const std::vector<BrickRecord>& bricks, const Dims3& n) {
  const float cap = float(kDistanceRadius + 1);
  std::vector<float> d(bricks.size());
  for (int64_t z = 0; z < n.z; ++z)
    for (int64_t y = 0; y < n.y; ++y)
      for (int64_t x = 0; x < n.x; ++x) {
        float best = cap;
        const int r = kDistanceRadius;
        for (int64_t qz = std::max<int64_t>(z - r, 0); qz <= std::min<int64_t>(z + r, n.z - 1); ++qz)
          for (int64_t qy = std::max<int64_t>(y - r, 0); qy <= std::min<int64_t>(y + r, n.y - 1); ++qy)
            for (int64_t qx = std::max<int64_t>(x - r, 0); qx <= std::min<int64_t>(x + r, n.x - 1); ++qx)
              if (bricks[size_t(qx + n.x * (qy + n.y * qz))].visible > 0.5f)
                best = std::min(best, float(std::max({std::abs(qx - x), std::abs(qy - y), std::abs(qz - z)})));
        d[size_t(x + n.x * (y + n.y * z))] = best;
      }
  return d;
}

Result<EmptySpaceGrid> EmptySpaceGrid::create(const vk::Context& ctx) {
  EmptySpaceGrid g;
  g.ctx_ = &ctx;
  try {
    using B = vk::BindingType;
    g.blockKernel_ = vk::Kernel(ctx, vk::describeKernel("block_range", k_block_range_comp_spv,
                                                        {B::CombinedImageSampler, B::StorageBuffer}, sizeof(BlockPush)));
    g.rangeKernel_ = vk::Kernel(ctx, vk::describeKernel("brick_range", k_brick_range_comp_spv,
                                                        {B::StorageBuffer, B::StorageBuffer}, sizeof(RangePush)));
    g.visibilityKernel_ = vk::Kernel(ctx, vk::describeKernel("brick_visibility", k_brick_visibility_comp_spv,
                                                             {B::StorageBuffer, B::StorageBuffer}, sizeof(VisibilityPush)));
    g.blockGradientKernel_ = vk::Kernel(ctx, vk::describeKernel("block_gradient", k_block_gradient_comp_spv,
                                                                {B::CombinedImageSampler, B::StorageBuffer}, sizeof(BlockPush)));
    g.surfaceBoundKernel_ = vk::Kernel(ctx, vk::describeKernel("surface_bound", k_surface_bound_comp_spv,
                                                               {B::StorageBuffer, B::StorageBuffer, B::StorageBuffer},
                                                               sizeof(SurfaceBoundPush)));
    g.distanceKernel_ = vk::Kernel(ctx, vk::describeKernel("brick_distance", k_brick_distance_comp_spv,
                                                           {B::StorageBuffer, B::StorageBuffer}, sizeof(DistancePush)));
    g.nearest_ = vk::Sampler::clampToEdge(ctx, VK_FILTER_NEAREST);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the empty-space grid kernels failed: ") + e.what());
  }
  return g;
}

void EmptySpaceGrid::recordBuild(VkCommandBuffer cmd, const vk::VolumeTexture& tex) {
  count_ = brickCountFor(tex.dims);
  const VkDeviceSize bytes = VkDeviceSize(count_.count()) * sizeof(BrickRecord);
  // Host-visible so tests and the benchmark can read the grid; the GPU reads it as any SSBO.
  if (bricks_.size() != bytes) {
    bricks_ = vk::Buffer(*ctx_, bytes, kBrickUsage, vk::MemoryUse::Readback);
    scratch_ = vk::Buffer(*ctx_, bytes, kBrickUsage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::DeviceLocal);
  }
  const Dims3 blocks = blockCountFor(tex.dims);
  blockCount_ = blocks;
  surfaceBoundBuilt_ = false;  // of the previous volume
  const VkDeviceSize blockBytes = VkDeviceSize(blocks.count()) * 2 * sizeof(float);
  if (blocks_.size() != blockBytes) blocks_ = vk::Buffer(*ctx_, blockBytes, kBrickUsage, vk::MemoryUse::DeviceLocal);
  const BlockPush bp{{int32_t(blocks.x), int32_t(blocks.y), int32_t(blocks.z), 0}};
  blockKernel_.dispatch(cmd,
                        {vk::DescriptorRef::sampledImage(tex.image.view(), nearest_.handle()),
                         vk::DescriptorRef::storageBuffer(blocks_)},
                        &bp, uint32_t((blocks.x + 3) / 4), uint32_t((blocks.y + 3) / 4), uint32_t((blocks.z + 3) / 4));
  computeBarrier(cmd);
  RangePush push{{int32_t(count_.x), int32_t(count_.y), int32_t(count_.z), 0},
                 {int32_t(blocks.x), int32_t(blocks.y), int32_t(blocks.z), 0},
                 {float(tex.valueScale), float(tex.valueOffset), 0.0f, 0.0f}};
  rangeKernel_.dispatch(cmd, {vk::DescriptorRef::storageBuffer(blocks_), vk::DescriptorRef::storageBuffer(bricks_)}, &push,
                        uint32_t((count_.x + 3) / 4), uint32_t((count_.y + 3) / 4), uint32_t((count_.z + 3) / 4));
  computeBarrier(cmd);
}

void EmptySpaceGrid::recordSurfaceBound(VkCommandBuffer cmd, const vk::VolumeTexture& tex) {
  const Dims3& n = blockCount_;
  const VkDeviceSize bytes = VkDeviceSize(n.count()) * sizeof(SurfaceBoundRecord);
  // Host-visible so tests can read it, as the bricks.
  if (surfaceBound_.size() != bytes) {
    surfaceBound_ = vk::Buffer(*ctx_, bytes, kBrickUsage, vk::MemoryUse::Readback);
    blockGradients_ = vk::Buffer(*ctx_, bytes / 2, kBrickUsage, vk::MemoryUse::DeviceLocal);
  }
  const uint32_t gx = uint32_t((n.x + 3) / 4), gy = uint32_t((n.y + 3) / 4), gz = uint32_t((n.z + 3) / 4);
  const BlockPush bp{{int32_t(n.x), int32_t(n.y), int32_t(n.z), 0}};
  blockGradientKernel_.dispatch(cmd,
                                {vk::DescriptorRef::sampledImage(tex.image.view(), nearest_.handle()),
                                 vk::DescriptorRef::storageBuffer(blockGradients_)},
                                &bp, gx, gy, gz);
  computeBarrier(cmd);
  const SurfaceBoundPush push{{int32_t(n.x), int32_t(n.y), int32_t(n.z), 0}, {float(tex.valueScale), float(tex.valueOffset), 0.0f, 0.0f}};
  surfaceBoundKernel_.dispatch(cmd,
                               {vk::DescriptorRef::storageBuffer(blocks_), vk::DescriptorRef::storageBuffer(blockGradients_),
                                vk::DescriptorRef::storageBuffer(surfaceBound_)},
                               &push, gx, gy, gz);
  computeBarrier(cmd);
  surfaceBoundBuilt_ = true;
}

std::vector<SurfaceBoundRecord> EmptySpaceGrid::readSurfaceBound() const {
  surfaceBound_.invalidate();
  std::vector<SurfaceBoundRecord> out(size_t(blockCount_.count()));
  std::memcpy(out.data(), surfaceBound_.mapped(), out.size() * sizeof(SurfaceBoundRecord));
  return out;
}

void EmptySpaceGrid::setVisibilityPrefix(const std::vector<uint32_t>& prefix) {
  const VkDeviceSize bytes = prefix.size() * sizeof(uint32_t);
  if (prefix_.size() != bytes) prefix_ = vk::Buffer(*ctx_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Upload);
  std::memcpy(prefix_.mapped(), prefix.data(), bytes);
  prefix_.flush();
  prefixEntries_ = uint32_t(prefix.size());
}

void EmptySpaceGrid::recordClassify(VkCommandBuffer cmd, const BrickCriterion& c) {
  const int64_t total = count_.count();
  if (c.kind == BrickCriterion::TransferFunction && prefix_.size() == 0)
    throw std::logic_error("EmptySpaceGrid: a transfer-function criterion needs setVisibilityPrefix first");
  // Without a prefix table (other criteria) the binding still needs a buffer: the ranges serve.
  const vk::Buffer& prefix = prefix_.size() ? prefix_ : bricks_;
  const float cap = float(kDistanceRadius + 1);
  VisibilityPush push{{float(c.tfValueMin), float(1.0 / (c.tfValueMax - c.tfValueMin)), float(prefixEntries_), float(total)},
                      {float(c.kind), float(c.a), float(c.b), cap}};
  visibilityKernel_.dispatch(cmd, {vk::DescriptorRef::storageBuffer(bricks_), vk::DescriptorRef::storageBuffer(prefix)},
                             &push, uint32_t((total + 63) / 64));
  computeBarrier(cmd);
  if (c.kind == BrickCriterion::All) return;  // every brick visible: distances stay 0
  // x: bricks_ -> scratch_, y: scratch_ -> bricks_, z: bricks_ -> scratch_, then copied back.
  for (int axis = 0; axis < 3; ++axis) {
    const vk::Buffer& from = axis == 1 ? scratch_ : bricks_;
    const vk::Buffer& to = axis == 1 ? bricks_ : scratch_;
    const DistancePush dp{{int32_t(count_.x), int32_t(count_.y), int32_t(count_.z), axis}, {kDistanceRadius, 0, 0, 0}};
    distanceKernel_.dispatch(cmd, {vk::DescriptorRef::storageBuffer(from), vk::DescriptorRef::storageBuffer(to)}, &dp,
                             uint32_t((count_.x + 3) / 4), uint32_t((count_.y + 3) / 4), uint32_t((count_.z + 3) / 4));
    computeBarrier(cmd);
  }
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const VkBufferCopy copy{0, 0, bricks_.size()};
  vkCmdCopyBuffer(cmd, scratch_.handle(), bricks_.handle(), 1, &copy);
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_HOST_READ_BIT);
}

std::vector<BrickRecord> EmptySpaceGrid::read() const {
  bricks_.invalidate();
  std::vector<BrickRecord> out(size_t(count_.count()));
  std::memcpy(out.data(), bricks_.mapped(), out.size() * sizeof(BrickRecord));
  return out;
}

Result<BrickRange> EmptySpaceGrid::buildRanges(const vk::Context& ctx, const vk::VolumeTexture& texture, int factor) {
  AF_ASSIGN(EmptySpaceGrid grid, create(ctx));
  try {
    vk::FrameContext frame(ctx);
    grid.recordBuild(frame.begin(), texture);
    frame.submit();
    frame.wait();
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("building the brick ranges failed: ") + e.what());
  }
  return coarsenBrickRanges(grid.read(), grid.brickCount(), factor);
}

}  // namespace af::render

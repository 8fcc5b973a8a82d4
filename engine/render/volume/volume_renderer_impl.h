// Internal state of VolumeRenderer, shared by its implementation files (volume_renderer.cpp:
// resources, classification and the ray caster's dispatch; volume_slicer.cpp: texture slicing).
#pragma once

#include <map>
#include <optional>
#include <tuple>

#include <nlohmann/json.hpp>

#include "render/volume/volume_renderer.h"
#include "shared/volume_render.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/graphics_pipeline.h"
#include "vk/image.h"

namespace af::render {

namespace volume_detail {

constexpr int kPreintegrationSize = 256;
constexpr int kPreintegrationSteps = 64;
constexpr int kGradientTableSize = 1024;
constexpr VkFormat kClassifiedFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

inline gpu::vec4 v4(const Vec3& v, double w = 0.0) { return {float(v.x), float(v.y), float(v.z), float(w)}; }
inline gpu::vec4 v4(double x, double y, double z, double w) { return {float(x), float(y), float(z), float(w)}; }
inline gpu::mat4 m4(const Mat4& m) {
  gpu::mat4 r;
  for (int c = 0; c < 4; ++c) r.columns[c] = {float(m[c][0]), float(m[c][1]), float(m[c][2]), float(m[c][3])};
  return r;
}

// The specialization constants of raycast.comp, in constant_id order.
using VariantKey = std::tuple<int, int, int, int, int, int, int, int>;
// Those of slice_volume.frag: classification, interpolation, shading.
using SliceVariantKey = std::tuple<int, int, int>;

// What the classification resources were built from; a change rebuilds them.
struct ClassificationKey {
  nlohmann::json tf;
  std::vector<std::pair<double, double>> gradientOpacity;
  nlohmann::json widgets;
  Classification classification = Classification::Post;
  double stepMm = 0.0;
  bool operator==(const ClassificationKey&) const = default;
};

}  // namespace volume_detail

struct VolumeRenderer::Impl {
  ~Impl() { frame.reset(); }  // the last frame may still read the members below
  const vk::Context* ctx = nullptr;
  vk::FrameContext frame;
  std::map<volume_detail::VariantKey, vk::Kernel> kernels;
  std::map<volume_detail::SliceVariantKey, vk::GraphicsPipeline> slicePipelines;
  vk::Kernel preintegrateKernel, preclassifyKernel;
  vk::Sampler linear, nearest;
  std::optional<vk::VolumeTexture> texture;
  Dims3 dims{0, 0, 0};
  Mat4 worldFromVoxel{1.0};
  std::optional<EmptySpaceGrid> grid;
  bool gridNeedsBuild = false;
  std::optional<BrickCriterion> gridCriterion;  // what the grid's visibility was computed for
  // Classification resources.
  std::optional<volume_detail::ClassificationKey> built;
  // The 1-D function of the last build (the settings' own, widened past any widgets:
  // transfer_tables.h coveringWidgets): the GPU table's axis, its uniforms and the grid's criterion.
  std::optional<TransferFunction> classifiedTf;
  vk::Image tfTable, gradientTable, widgetTable, preintegrated, classified;
  vk::Buffer uniforms, groupStats;
  vk::Buffer sliceUniforms, sliceVertices;
  vk::TimestampQueries queries;
  // adaptiveResultBound (render_settings.h): probe with the bound, probe without, hold the choice.
  struct BoundChoice {
    enum class Phase { ProbeWith, ProbeWithout, Hold } phase = Phase::ProbeWith;
    CompositeMode mode = CompositeMode::Mip;
    double withMs = 0.0;
    bool useBound = true;
    int holdLeft = 0;
  } bound;

  Status ensureKernel(const volume_detail::VariantKey& key);
  void prepareClassification(VkCommandBuffer cmd, const VolumeRenderSettings& s, bool& rebuilt);
  void fillUniforms(const geometry::RayGrid& grid, const VolumeRenderSettings& s, int width, int height,
                    gpu::VolumeRenderUniforms& u) const;
  // True when the grid changed (the slicer reads it on the CPU).
  bool recordPreparation(VkCommandBuffer cmd, const VolumeRenderSettings& s, bool& rebuilt);
  void recordRaycast(VkCommandBuffer cmd, const geometry::RayGrid& rays, const VolumeRenderSettings& s, RenderTarget& target);
  // Texture slicing (volume_slicer.cpp): records the slices of the camera's view into the
  // target, back to front; returns the number of slices drawn.
  Result<int> recordSlices(VkCommandBuffer cmd, const geometry::Camera& camera, const VolumeRenderSettings& s,
                           RenderTarget& target);
};

}  // namespace af::render

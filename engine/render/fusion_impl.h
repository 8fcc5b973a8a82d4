// Internal state of FusionRenderer, shared by its two implementation files
// (fusion_renderer.cpp: layers and set-up; fusion_frame.cpp: per-frame recording).
#pragma once

#include <chrono>
#include <optional>

#include "core/timing.h"
#include "render/fusion_renderer.h"
#include "render/fusion_resources.h"
#include "shared/fusion.h"

namespace af::render {

namespace fusion_detail {
inline gpu::vec4 v4(const Vec3& v, double w = 0.0) { return {float(v.x), float(v.y), float(v.z), float(w)}; }
inline gpu::mat4 m4(const Mat4& m) {
  gpu::mat4 r;
  for (int c = 0; c < 4; ++c) r.columns[c] = {float(m[c][0]), float(m[c][1]), float(m[c][2]), float(m[c][3])};
  return r;
}
}  // namespace fusion_detail

struct FusionRenderer::Impl {
  // A frame whose fence wait failed may still be running: wait for it before any member (the
  // layers below are declared after `commands`, so they would be destroyed first) is freed.
  ~Impl() { commands.reset(); }
  const vk::Context* ctx = nullptr;
  FusionTargets targets;
  FusionPipelines pipelines;
  vk::Sampler linear;
  vk::Buffer uniforms, raw, history, readback;  // history: the recursive filter's state
  vk::Buffer sliceVertices;
  vk::TimestampQueries queries;
  vk::ReusableCommands commands;  // one command buffer and fence for every frame
  std::optional<MeshLayerGpu> mesh;
  std::optional<SoftTissueGpu> soft;
  bool haveLayer = false;     // a layer image from an earlier frame is stored
  bool stateValid = false;    // the temporal filter has a history
  bool readBack = true;       // copy each frame to the host (off: it stays in targets.output)
  bool readBackRgba8 = false; // ... as its bytes (FusionFrame::rgba8), not converted to floats
  VkFrontFace meshFrontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;  // of this frame's C-arm geometry

  size_t pixelCount() const { return size_t(targets.width) * targets.height; }
  void updateVisibleBricks();
  void fillUniforms(const geometry::CarmGeometry& g, const FluoroBlendSettings& blend, bool advanceFilter,
                    bool resetFilter, gpu::FusionUniforms& u) const;
  SliceGeometry buildSlices(const geometry::CarmGeometry& g) const;
  void recordLayers(VkCommandBuffer cmd, uint32_t sliceVertexCount);
  void recordBlend(VkCommandBuffer cmd);
  Result<vk::Buffer> readAttachment(const vk::Image& image, VkImageAspectFlags aspect, VkImageLayout layout,
                                    size_t bytesPerPixel);
};


}  // namespace af::render

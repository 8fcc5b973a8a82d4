// DrrRenderer: digitally reconstructed radiographs (X-ray line integrals) on the GPU through a
// perspective source/detector geometry (core/perspective_projection.h holds the CPU reference).
#pragma once

#include "core/perspective_projection.h"
#include "render/image_kernel.h"

namespace af::render {

class DrrRenderer {
 public:
  static Result<DrrRenderer> create(const vk::Context& ctx);

  // Optical depth per pixel (sum of mu * ds); intensity is exp(-depth) times the incident dose.
  Result<Image> lineIntegrals(const vk::VolumeTexture& texture, const Mat4& voxelFromWorld,
                              const PerspectiveProjection& projection, const AttenuationMap& attenuation,
                              KernelTiming* timing = nullptr) const;

 private:
  const vk::Context* ctx_ = nullptr;
  vk::Kernel kernel_;
  vk::Sampler sampler_;
};

}  // namespace af::render

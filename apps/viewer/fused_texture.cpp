#include "apps/viewer/fused_texture.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "vk/context.h"

namespace af::app {

FusedTexture::FusedTexture(const vk::Context& ctx, int width, int height)
    : width_(width),
      height_(height),
      image_(ctx, vk::ImageDesc{VK_IMAGE_TYPE_2D, VK_FORMAT_R8G8B8A8_UNORM, {uint32_t(width), uint32_t(height), 1},
                                VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                VK_IMAGE_ASPECT_COLOR_BIT}),
      staging_(ctx, VkDeviceSize(width) * VkDeviceSize(height) * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::Upload) {}

void FusedTexture::write(const Image& rgb) {
  if (rgb.width > width_ || rgb.height > height_ || rgb.width <= 0 || rgb.height <= 0 || rgb.channels != 3)
    throw std::invalid_argument("fused view: a " + std::to_string(rgb.width) + " x " + std::to_string(rgb.height) +
                                " frame for a (at most) " + std::to_string(width_) + " x " + std::to_string(height_) + " cell");
  uint8_t* out = staging_.as<uint8_t>();
  const float* in = rgb.pixels.data();
  // The session's GPU frames were RGBA8 read back as k / 255: rounding gives k back exactly
  // (+ 0.5 and truncation, not lround: this loop runs over every pixel of every frame).
  for (size_t i = 0, n = size_t(rgb.width) * size_t(rgb.height); i < n; ++i, in += 3, out += 4) {
    for (int c = 0; c < 3; ++c) out[c] = uint8_t(std::clamp(in[c], 0.0f, 1.0f) * 255.0f + 0.5f);
    out[3] = 255;
  }
  staging_.flush();
  written_ = true;
  writtenWidth_ = rgb.width;
  writtenHeight_ = rgb.height;
}

void FusedTexture::write(const std::vector<uint8_t>& rgba8, int width, int height) {
  if (width > width_ || height > height_ || width <= 0 || height <= 0 || rgba8.size() != size_t(width) * size_t(height) * 4)
    throw std::invalid_argument("fused view: a " + std::to_string(width) + " x " + std::to_string(height) +
                                " RGBA8 frame of " + std::to_string(rgba8.size()) + " bytes for a (at most) " +
                                std::to_string(width_) + " x " + std::to_string(height_) + " cell");
  std::memcpy(staging_.mapped(), rgba8.data(), rgba8.size());
  staging_.flush();
  written_ = true;
  writtenWidth_ = width;
  writtenHeight_ = height;
}

ViewBlit FusedTexture::blit(const Rect& cell) const {
  if (!written_) return {};
  ViewBlit b{image_.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_FORMAT_R8G8B8A8_UNORM, writtenWidth_,
             writtenHeight_, cell};
  b.upload = staging_.handle();
  return b;
}

}  // namespace af::app

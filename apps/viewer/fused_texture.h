// The fused cell's image on the window's device. The fused view is drawn by the live session on
// a device of its own (or on the CPU when no device is usable), so its frames reach the window
// as CPU images (LiveFrame::rgb): each is written as RGBA8 into a mapped staging buffer and the
// composer's frame copies it into this image before the blits (no submission of its own).
#pragma once

#include "apps/viewer/frame_composer.h"
#include <cstdint>
#include <vector>

#include "core/image.h"
#include "vk/buffer.h"
#include "vk/image.h"

namespace af::vk {
class Context;
}

namespace af::app {

class FusedTexture {
 public:
  FusedTexture(const vk::Context& ctx, int width, int height);

  // Between frames only (after FrameComposer::waitForPreviousFrame): the previous frame's copy
  // has read the staging buffer by then. rgb: 3 channels in [0, 1], at most width x height (a
  // reduced moving frame fills the image's corner and the blit scales that part to the cell).
  void write(const Image& rgb);
  // The same from RGBA8 bytes (rows top down) of a width x height frame: copied as they are.
  void write(const std::vector<uint8_t>& rgba8, int width, int height);
  // The blit of the image into `cell`, with the copy from the staging buffer recorded first
  // (every frame: the staging buffer always holds the latest image, so a frame the swapchain
  // dropped loses nothing). Empty before the first write.
  ViewBlit blit(const Rect& cell) const;

 private:
  int width_, height_;
  int writtenWidth_ = 0, writtenHeight_ = 0;
  vk::Image image_;
  vk::Buffer staging_;
  bool written_ = false;
};

}  // namespace af::app

// Lookup tables as textures: an RGBA32F 2-D image holding rows of (r, g, b, a) entries, uploaded
// once per change and left readable by any shader stage (transfer functions, pre-integration).
#pragma once

#include <vector>

#include "vk/image.h"

namespace af::vk {
class Context;
}

namespace af::render {

vk::Image uploadTransferTable(const vk::Context& ctx, const std::vector<float>& rgba, uint32_t width, uint32_t height);

}  // namespace af::render

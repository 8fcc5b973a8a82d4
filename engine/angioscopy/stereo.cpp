#include "angioscopy/stereo.h"

#include <cmath>

namespace af::angioscopy {

Result<StereoLayout> stereoLayoutFromName(const std::string& name) {
  if (name == "sbs") return StereoLayout::SideBySide;
  if (name == "anaglyph") return StereoLayout::Anaglyph;
  return makeError(ErrorCode::InvalidArgument, "unknown stereo layout '" + name + "' (one of sbs, anaglyph)");
}

Result<StereoPair> makeStereoPair(const geometry::PinholeParams& centre, const StereoParams& st) {
  if (!(st.eyeSeparationMm > 0.0 && st.eyeSeparationMm <= 1000.0))
    return makeError(ErrorCode::InvalidArgument,
                     "eye separation " + std::to_string(st.eyeSeparationMm) + " mm is outside (0, 1000] mm");
  if (!(st.convergenceMm > 0.0 && st.convergenceMm <= 1e6))
    return makeError(ErrorCode::InvalidArgument,
                     "convergence distance " + std::to_string(st.convergenceMm) + " mm is outside (0, 1e6] mm");
  AF_ASSIGN(geometry::PinholeCamera c, geometry::PinholeCamera::create(centre));
  const double shift = st.eyeSeparationMm / (2.0 * st.convergenceMm * c.pixelSlope());
  StereoPair p{centre, centre};
  p.left.eyeMm = centre.eyeMm - 0.5 * st.eyeSeparationMm * c.right();
  p.right.eyeMm = centre.eyeMm + 0.5 * st.eyeSeparationMm * c.right();
  p.left.shiftPx = centre.shiftPx - shift;
  p.right.shiftPx = centre.shiftPx + shift;
  AF_TRY(geometry::PinholeCamera::create(p.left));  // the shift within its range
  AF_TRY(geometry::PinholeCamera::create(p.right));
  return p;
}

Result<Image> composeStereo(const Image& left, const Image& right, StereoLayout layout) {
  if (left.width != right.width || left.height != right.height || left.channels != 4 || right.channels != 4)
    return makeError(ErrorCode::InvalidArgument, "stereo eyes must be rgba images of the same size");
  const int w = left.width, h = left.height;
  if (layout == StereoLayout::SideBySide) {
    Image out(2 * w, h, 4);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 4; ++c) {
          out.at(x, y, c) = left.at(x, y, c);
          out.at(x + w, y, c) = right.at(x, y, c);
        }
    return out;
  }
  Image out(w, h, 4);
  auto luminance = [](const Image& im, int x, int y) {
    return 0.2126f * im.at(x, y, 0) + 0.7152f * im.at(x, y, 1) + 0.0722f * im.at(x, y, 2);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float l = luminance(left, x, y), r = luminance(right, x, y);
      out.at(x, y, 0) = l;
      out.at(x, y, 1) = r;
      out.at(x, y, 2) = r;
      out.at(x, y, 3) = std::max(left.at(x, y, 3), right.at(x, y, 3));
    }
  return out;
}

}  // namespace af::angioscopy

#include "motion/shift_search.h"

#include <algorithm>
#include <cmath>

namespace af::motion {

namespace {

double ncc(double n, double sa, double sb, double saa, double sbb, double sab) {
  if (n < 2) return 0.0;
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  return va > 0.0 && vb > 0.0 ? (sab - sa * sb / n) / std::sqrt(va * vb) : 0.0;
}

// Vertex offset of the parabola through (-1, a), (0, b), (1, c), within half a pixel.
double parabolaOffset(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  if (!(curvature < 0.0)) return 0.0;
  return std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
}

}  // namespace

double shiftedGradientCorrelation(const AnalysedView& view, const Gradients& model, int dx, int dy) {
  const Gradients& f = view.frame;
  double n = 0, sx[5] = {}, sy[5] = {};  // sums: a, b, aa, bb, ab
  for (int y = std::max(1, 1 + dy); y < std::min(f.height - 1, f.height - 1 + dy); ++y)
    for (int x = std::max(1, 1 + dx); x < std::min(f.width - 1, f.width - 1 + dx); ++x) {
      const size_t i = size_t(y) * f.width + x;
      if (!view.mask[i]) continue;
      const size_t j = size_t(y - dy) * f.width + (x - dx);
      const double ax = f.dx[i], bx = model.dx[j], ay = f.dy[i], by = model.dy[j];
      n += 1;
      sx[0] += ax, sx[1] += bx, sx[2] += ax * ax, sx[3] += bx * bx, sx[4] += ax * bx;
      sy[0] += ay, sy[1] += by, sy[2] += ay * ay, sy[3] += by * by, sy[4] += ay * by;
    }
  return 0.5 * (ncc(n, sx[0], sx[1], sx[2], sx[3], sx[4]) + ncc(n, sy[0], sy[1], sy[2], sy[3], sy[4]));
}

ShiftSearch searchTranslation(const std::vector<AnalysedView>& views, const std::vector<Gradients>& models, int radiusPx) {
  ShiftSearch out;
  // Normal equations of sum_v |A_v t - s_v|^2, A_v's rows the image shift per mm along u and v.
  Mat3 normal(0.0);
  Vec3 rhs(0.0);
  for (size_t v = 0; v < views.size(); ++v) {
    const AnalysedView& view = views[v];
    int bestX = 0, bestY = 0;
    double best = -2.0;
    const int r = std::min(radiusPx, std::min(view.frame.width, view.frame.height) / 4);
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const double s = shiftedGradientCorrelation(view, models[v], dx, dy);
        if (s > best) best = s, bestX = dx, bestY = dy;
      }
    const double zero = shiftedGradientCorrelation(view, models[v], 0, 0);
    Vec2 shift(bestX, bestY);
    if (std::abs(bestX) < r)
      shift.x += parabolaOffset(shiftedGradientCorrelation(view, models[v], bestX - 1, bestY), best,
                                shiftedGradientCorrelation(view, models[v], bestX + 1, bestY));
    if (std::abs(bestY) < r)
      shift.y += parabolaOffset(shiftedGradientCorrelation(view, models[v], bestX, bestY - 1), best,
                                shiftedGradientCorrelation(view, models[v], bestX, bestY + 1));
    out.shiftPx.push_back(shift);
    out.similarityAtZero.push_back(zero);
    out.similarityAtShift.push_back(best);
    const geometry::CarmGeometry& g = view.geometry;
    const Vec3 rowU = g.detectorUWorld * (g.magnificationAtIsocenter / g.pixelPitchMm.x);
    const Vec3 rowV = g.detectorVWorld * (g.magnificationAtIsocenter / g.pixelPitchMm.y);
    normal += glm::outerProduct(rowU, rowU) + glm::outerProduct(rowV, rowV);
    rhs += rowU * shift.x + rowV * shift.y;
  }
  const double ridge = 1e-6 * (normal[0][0] + normal[1][1] + normal[2][2]);
  out.translationMm = glm::inverse(normal + Mat3(ridge)) * rhs;
  return out;
}

}  // namespace af::motion

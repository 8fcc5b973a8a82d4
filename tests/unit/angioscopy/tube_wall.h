// The angioscopy classification in physical units of a tube from support/tube_volume.h: opaque
// (tauMax per mm) below 40 % of the contrast, transparent above 60 %, linear in between.
#pragma once

#include "render/transfer_function.h"
#include "support/tube_volume.h"

namespace af::test {

inline render::TransferFunction tubeWallFunction(double contrast, double tauMax) {
  return render::TransferFunction::create({{0.0, {0.8, 0.4, 0.35}, tauMax},
                                           {0.4 * contrast, {0.85, 0.45, 0.4}, tauMax},
                                           {0.6 * contrast, {0.95, 0.7, 0.6}, 0.0},
                                           {contrast, {1.0, 1.0, 1.0}, 0.0}})
      .value();
}

}  // namespace af::test

// The valid ranges of the options the trace tool and the viewer share (docs/INPUT_RANGES.md):
// one definition, so `angiofuse-trace --width` and `angiofuse-viewer --width` cannot drift.
#pragma once

#include "core/input_range.h"

namespace af::app {

// The phantom session's detector and the view area: below 64 px the overlays do not fit; a
// 4096^2 fused frame is 256 MiB of RGBA float per target.
inline constexpr InputRange kLiveViewPxRange{64.0, 4096.0, "px",
                                             "overlays need 64 px; 4096^2 RGBA float targets are 256 MiB each", true};
inline constexpr InputRange kMotionCheckPeriodSRange{0.0, 3600.0, "s", "0: no checks; an hour between checks is none"};
inline constexpr InputRange kTraceFramesPerPhaseRange{1.0, 100000.0, "frames", "about an hour of frames at 30 frames/s",
                                                      true};
inline constexpr InputRange kViewerFramesRange{1.0, 1000000.0, "frames", "about 9 hours at 30 frames/s", true};
inline constexpr InputRange kSoakMinutesRange{0.5, 600.0, "min", "a soak of 30 s to 10 hours"};

}  // namespace af::app

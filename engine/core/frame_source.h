// FrameSource: the one interface through which fluoroscopy frames reach the renderer, whether
// they come from files (engine/io: PNG/TIFF sequences, video), the simulator (engine/sim) or,
// in a clinical set-up, a frame grabber.
#pragma once

#include <optional>
#include <string>

#include "core/image.h"
#include "core/input_range.h"
#include "core/result.h"

namespace af {

// A frame stream's rate (docs/INPUT_RANGES.md): the scene's fluoro.fps, the simulator's and the
// video writer's. Pulsed fluoroscopy runs at 7.5..30 frames/s.
inline constexpr InputRange kFramesPerSecondRange{0.1, 1000.0, "frames/s", "pulsed fluoroscopy runs at 7.5..30"};

struct FluoroFrame {
  Image image;           // 1 channel, values in [0, 1] (display intensity, bright = less attenuation)
  int index = 0;         // frame number from the start of the stream
  double timeSeconds = 0.0;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame, std::nullopt at the end of the stream, or an error (bad file mid-stream).
  virtual Result<std::optional<FluoroFrame>> next() = 0;
  virtual double framesPerSecond() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual std::string describe() const = 0;
};

}  // namespace af

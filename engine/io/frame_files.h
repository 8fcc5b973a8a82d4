// Fluoroscopy frames from and to files: PNG/TIFF sequences (8 or 16 bit, sorted by name) and
// video files through OpenCV's videoio; writers for both (a PNG sequence or an MJPG AVI).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/frame_source.h"

namespace af::io {

// A folder of .png/.tif/.tiff frames, or a single video file (.avi, .mp4, .mkv, ...).
Result<std::unique_ptr<FrameSource>> openFrameSource(const std::string& path, double framesPerSecond = 15.0);

class FrameWriter {
 public:
  virtual ~FrameWriter() = default;
  virtual Status write(const Image& frame) = 0;  // values in [0, 1]
  virtual Status close() = 0;
};

// "DIR/" or a path without a video extension: PNG sequence frame_00000.png...; ".avi": MJPG video.
Result<std::unique_ptr<FrameWriter>> createFrameWriter(const std::string& path, int width, int height,
                                                       double framesPerSecond);

}  // namespace af::io

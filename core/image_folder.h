#pragma once
// A folder of numbered images at a fixed rate, with no other sensors (Davison's MonoSLAM
// sequence: rawoutput0000.pgm ... rawoutput0499.pgm at 30 Hz). Frames are referenced, not
// decoded (LoadCameraFrame reads one when needed).

#include <string>
#include <vector>

#include "core/camera_frame_ref.h"

namespace mimic::core {

struct ImageFolder {
  std::string dir;
  double rate_hz = 0.0;
  std::vector<CameraFrameRef> frames;  // sorted by file name; t_k = round(k * 1e9 / rate_hz) ns
};

// The extensions LoadImageFolder takes by default (matched case-insensitively).
std::vector<std::string> DefaultImageExtensions();

// The files of `dir` whose extension is one of `extensions` (".pgm", matched ignoring case),
// sorted by file name (byte order, so numbers in names must be zero-padded, as camera
// recorders write them); frame k (from 0) gets t_k = round(k * 1e9 / rate_hz) ns.
// Throws core::Error naming the folder when it is missing or has no such image, or when
// rate_hz is not positive and finite.
ImageFolder LoadImageFolder(const std::string& dir, double rate_hz,
                            const std::vector<std::string>& extensions = DefaultImageExtensions());

}  // namespace mimic::core

#include "core/image_folder.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/number_format.h"

namespace mimic::core {

namespace {

namespace fs = std::filesystem;

std::string Lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string JoinExtensions(const std::vector<std::string>& extensions) {
  std::string out;
  for (const std::string& e : extensions) out += (out.empty() ? "" : ", ") + e;
  return out;
}

}  // namespace

std::vector<std::string> DefaultImageExtensions() {
  return {".pgm", ".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".tif", ".tiff"};
}

ImageFolder LoadImageFolder(const std::string& dir, double rate_hz,
                            const std::vector<std::string>& extensions) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    ThrowFileError(dir, "frame rate " + FormatExact(rate_hz) + " Hz must be positive and finite");
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) ThrowFileError(dir, "image folder not found");

  std::vector<std::string> wanted;
  for (const std::string& e : extensions) wanted.push_back(Lowercase(e));

  std::vector<fs::path> images;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code entry_ec;  // a broken link is skipped, not a failure to list the folder
    if (!it->is_regular_file(entry_ec)) continue;
    const std::string extension = Lowercase(it->path().extension().string());
    if (std::find(wanted.begin(), wanted.end(), extension) != wanted.end())
      images.push_back(it->path());
  }
  if (ec) ThrowFileError(dir, "cannot list image folder: " + ec.message());
  if (images.empty())
    ThrowFileError(dir, "no images (" + JoinExtensions(extensions) + ") in folder");
  std::sort(images.begin(), images.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string() < b.filename().string();
  });

  ImageFolder folder;
  folder.dir = dir;
  folder.rate_hz = rate_hz;
  folder.frames.reserve(images.size());
  for (std::size_t k = 0; k < images.size(); ++k) {
    CameraFrameRef frame;
    // From the index, not by accumulating a period, so that 1/30 s does not drift.
    frame.t_ns = static_cast<Timestamp_ns>(
        std::llround(static_cast<double>(k) * kNanosecondsPerSecond / rate_hz));
    frame.path = images[k].string();
    folder.frames.push_back(std::move(frame));
  }
  return folder;
}

}  // namespace mimic::core

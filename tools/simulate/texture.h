#pragma once
// Grey textures of planar surfaces: a texel grid over the surface's (u, v) extent in metres,
// sampled bilinearly, and the procedural generator that paints corner-rich patterns on them.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tools/simulate/random.h"
#include "tools/simulate/scene_options.h"

namespace mimic::tools::simulate {

// A texture while it is being painted: full-precision texels.
class TextureCanvas {
 public:
  // width x height texels of texel_m each, all of albedo `grey`.
  TextureCanvas(int width, int height, double texel_m, float grey);

  int width() const { return width_; }
  int height() const { return height_; }
  double texel_m() const { return texel_m_; }
  float& at(int iu, int iv) { return texels_[static_cast<size_t>(iv) * width_ + iu]; }
  float at(int iu, int iv) const { return texels_[static_cast<size_t>(iv) * width_ + iu]; }

 private:
  int width_;
  int height_;
  double texel_m_;
  std::vector<float> texels_;
};

// A finished texture: texels rounded to 8-bit albedo (a quarter of the memory of floats, so
// a room's textures stay in cache; the images are 8-bit anyway).
class Texture {
 public:
  Texture() = default;
  explicit Texture(const TextureCanvas& canvas);
  // A uniform texture of one texel.
  static Texture Plain(double texel_m, float grey);

  int width() const { return width_; }
  int height() const { return height_; }
  double texel_m() const { return texel_m_; }
  float at(int iu, int iv) const { return texels_[static_cast<size_t>(iv) * width_ + iu]; }

  // Bilinear interpolation between texel centres; texel (iu, iv) covers
  // [iu, iu + 1) x [iv, iv + 1) texels, so its centre is at ((iu + 0.5), (iv + 0.5)) * texel_m.
  // Outside the grid the border texels extend.
  float Sample(float u_m, float v_m) const {
    const float x = u_m * inv_texel_ - kHalf;
    const float y = v_m * inv_texel_ - kHalf;
    const float xf = std::floor(x), yf = std::floor(y);
    const float ax = x - xf, ay = y - yf;
    int x0 = static_cast<int>(xf), y0 = static_cast<int>(yf);
    int x1 = x0 + 1, y1 = y0 + 1;
    x0 = std::clamp(x0, 0, width_ - 1);
    x1 = std::clamp(x1, 0, width_ - 1);
    y0 = std::clamp(y0, 0, height_ - 1);
    y1 = std::clamp(y1, 0, height_ - 1);
    const std::uint8_t* row0 = &texels_[static_cast<size_t>(y0) * width_];
    const std::uint8_t* row1 = &texels_[static_cast<size_t>(y1) * width_];
    const float a = row0[x0], b = row0[x1], c = row1[x0], d = row1[x1];
    const float top = a + ax * (b - a);
    const float bottom = c + ax * (d - c);
    return top + ay * (bottom - top);
  }

 private:
  static constexpr float kHalf = 0.5f;
  int width_ = 1;
  int height_ = 1;
  double texel_m_ = 1.0;
  float inv_texel_ = 1.0f;
  std::vector<std::uint8_t> texels_ = std::vector<std::uint8_t>(1, 0);
};

// A procedural texture covering size_u_m x size_v_m, drawn from `rng` (see TextureOptions).
Texture GenerateTexture(double size_u_m, double size_v_m, const TextureOptions& options, Rng* rng);

}  // namespace mimic::tools::simulate

#include "tools/simulate/texture.h"

#include <glog/logging.h>

namespace mimic::tools::simulate {

namespace {

// Disc edges are anti-aliased in the texture: texels within this many texels of the rim are
// covered by kDiscSubsamples^2 sub-texel samples instead of one.
constexpr double kDiscRimWidth_texels = 0.75;
constexpr int kDiscSubsamples = 4;
constexpr double kHalf = 0.5;
constexpr long kMaxGrey = 255;

enum class Shape { kRectangle, kDisc, kChecker };

// Paints grey over the texels whose centres lie in [u0, u1) x [v0, v1) (metres).
void PaintRectangle(TextureCanvas* t, double u0, double v0, double u1, double v1, float grey) {
  const double inv = 1.0 / t->texel_m();
  const int iu0 = std::max(0, static_cast<int>(std::ceil(u0 * inv - kHalf)));
  const int iv0 = std::max(0, static_cast<int>(std::ceil(v0 * inv - kHalf)));
  const int iu1 = std::min(t->width(), static_cast<int>(std::ceil(u1 * inv - kHalf)));
  const int iv1 = std::min(t->height(), static_cast<int>(std::ceil(v1 * inv - kHalf)));
  for (int iv = iv0; iv < iv1; ++iv) {
    for (int iu = iu0; iu < iu1; ++iu) t->at(iu, iv) = grey;
  }
}

// Paints a disc, blending the rim texels by their covered fraction.
void PaintDisc(TextureCanvas* t, double cu, double cv, double radius, float grey) {
  const double s = t->texel_m();
  const double inv = 1.0 / s;
  const double rim = kDiscRimWidth_texels * s;
  const int iu0 = std::max(0, static_cast<int>(std::floor((cu - radius) * inv)));
  const int iv0 = std::max(0, static_cast<int>(std::floor((cv - radius) * inv)));
  const int iu1 = std::min(t->width() - 1, static_cast<int>(std::floor((cu + radius) * inv)));
  const int iv1 = std::min(t->height() - 1, static_cast<int>(std::floor((cv + radius) * inv)));
  for (int iv = iv0; iv <= iv1; ++iv) {
    for (int iu = iu0; iu <= iu1; ++iu) {
      const double du = (iu + kHalf) * s - cu, dv = (iv + kHalf) * s - cv;
      const double d = std::sqrt(du * du + dv * dv);
      if (d <= radius - rim) {
        t->at(iu, iv) = grey;
      } else if (d < radius + rim) {
        int inside = 0;
        for (int a = 0; a < kDiscSubsamples; ++a) {
          for (int b = 0; b < kDiscSubsamples; ++b) {
            const double su = (iu + (a + kHalf) / kDiscSubsamples) * s - cu;
            const double sv = (iv + (b + kHalf) / kDiscSubsamples) * s - cv;
            if (su * su + sv * sv <= radius * radius) ++inside;
          }
        }
        const float cover = static_cast<float>(inside) / (kDiscSubsamples * kDiscSubsamples);
        t->at(iu, iv) += cover * (grey - t->at(iu, iv));
      }
    }
  }
}

void PaintChecker(TextureCanvas* t, double u0, double v0, double cell, int cells, float grey_a,
                  float grey_b) {
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      PaintRectangle(t, u0 + i * cell, v0 + j * cell, u0 + (i + 1) * cell, v0 + (j + 1) * cell,
                     ((i + j) % 2 == 0) ? grey_a : grey_b);
    }
  }
}

}  // namespace

TextureCanvas::TextureCanvas(int width, int height, double texel_m, float grey)
    : width_(width), height_(height), texel_m_(texel_m), texels_(static_cast<size_t>(width) * height, grey) {
  CHECK_GT(width, 0);
  CHECK_GT(height, 0);
  CHECK_GT(texel_m, 0.0);
}

Texture::Texture(const TextureCanvas& canvas)
    : width_(canvas.width()),
      height_(canvas.height()),
      texel_m_(canvas.texel_m()),
      inv_texel_(static_cast<float>(1.0 / canvas.texel_m())),
      texels_(static_cast<size_t>(canvas.width()) * canvas.height()) {
  for (int iv = 0; iv < height_; ++iv) {
    for (int iu = 0; iu < width_; ++iu) {
      texels_[static_cast<size_t>(iv) * width_ + iu] =
          static_cast<std::uint8_t>(std::clamp(std::lround(canvas.at(iu, iv)), 0L, kMaxGrey));
    }
  }
}

Texture Texture::Plain(double texel_m, float grey) { return Texture(TextureCanvas(1, 1, texel_m, grey)); }

Texture GenerateTexture(double size_u_m, double size_v_m, const TextureOptions& o, Rng* rng) {
  const int width = std::max(1, static_cast<int>(std::ceil(size_u_m / o.texel_m)));
  const int height = std::max(1, static_cast<int>(std::ceil(size_v_m / o.texel_m)));
  TextureCanvas texture(width, height, o.texel_m,
                  static_cast<float>(rng->Uniform(o.background_grey_min, o.background_grey_max)));

  // Shapes are drawn in a random order of kinds, so that each kind overlaps the others.
  const double area_m2 = size_u_m * size_v_m;
  const double density = o.rectangles_per_m2 + o.discs_per_m2 + o.checkers_per_m2;
  const int count = static_cast<int>(std::lround(density * area_m2));
  for (int k = 0; k < count; ++k) {
    const double pick = rng->Uniform(0.0, density);
    const Shape shape = pick < o.rectangles_per_m2                   ? Shape::kRectangle
                        : pick < o.rectangles_per_m2 + o.discs_per_m2 ? Shape::kDisc
                                                                      : Shape::kChecker;
    const double cu = rng->Uniform(0.0, size_u_m);
    const double cv = rng->Uniform(0.0, size_v_m);
    const float grey = static_cast<float>(rng->Uniform(o.grey_min, o.grey_max));
    switch (shape) {
      case Shape::kRectangle: {
        const double w = rng->LogUniform(o.rectangle_min_m, o.rectangle_max_m);
        const double h = rng->LogUniform(o.rectangle_min_m, o.rectangle_max_m);
        PaintRectangle(&texture, cu - kHalf * w, cv - kHalf * h, cu + kHalf * w, cv + kHalf * h, grey);
        break;
      }
      case Shape::kDisc:
        PaintDisc(&texture, cu, cv, rng->LogUniform(o.disc_min_radius_m, o.disc_max_radius_m), grey);
        break;
      case Shape::kChecker: {
        // The second grey is half the grey range away from the first (within the range), so
        // the two always contrast by that much.
        const double cell = rng->LogUniform(o.checker_cell_min_m, o.checker_cell_max_m);
        const double half_range = kHalf * (o.grey_max - o.grey_min);
        const double mid = kHalf * (o.grey_max + o.grey_min);
        const float other = static_cast<float>(grey < mid ? grey + half_range : grey - half_range);
        PaintChecker(&texture, cu, cv, cell, o.checker_cells, grey, other);
        break;
      }
    }
  }
  return Texture(texture);
}

}  // namespace mimic::tools::simulate

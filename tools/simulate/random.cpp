#include "tools/simulate/random.h"

#include <cmath>
#include <limits>

namespace mimic::tools::simulate {

namespace {

// SplitMix64's increment and finalizer constants (Steele, Lea, Flood 2014).
constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;
constexpr std::uint64_t kMix1 = 0xBF58476D1CE4E5B9ull;
constexpr std::uint64_t kMix2 = 0x94D049BB133111EBull;
constexpr int kShift1 = 30;
constexpr int kShift2 = 27;
constexpr int kShift3 = 31;

// A double has 53 significant bits: keep the top 53 of the 64 and scale by 2^-53.
constexpr int kDiscardedBits = 64 - std::numeric_limits<double>::digits;
constexpr double kTwoToMinus53 = 1.0 / static_cast<double>(1ull << std::numeric_limits<double>::digits);


std::uint64_t SplitMix64(std::uint64_t x) {
  x += kGoldenGamma;
  x = (x ^ (x >> kShift1)) * kMix1;
  x = (x ^ (x >> kShift2)) * kMix2;
  return x ^ (x >> kShift3);
}

}  // namespace

std::uint64_t StreamSeed(std::uint64_t seed, RandomStream stream, std::uint64_t index) {
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ static_cast<std::uint64_t>(stream)) ^ index);
}

double Rng::Uniform01() { return static_cast<double>(engine_() >> kDiscardedBits) * kTwoToMinus53; }

double Rng::LogUniform(double lo, double hi) { return lo * std::exp(Uniform01() * std::log(hi / lo)); }

std::int64_t Rng::UniformInt(std::int64_t lo, std::int64_t hi) {
  const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
  if (span == 0) return static_cast<std::int64_t>(engine_());  // the whole 64-bit range
  // Accept only draws below the largest multiple of span, so every value is equally likely.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % span;
  std::uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return lo + static_cast<std::int64_t>(x % span);
}

double Rng::Normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  // Marsaglia's polar method: a point uniform in the unit disc (by rejection, accepted with
  // probability pi/4) gives two independent normals without trigonometry.
  double x, y, r2;
  do {
    x = 2.0 * Uniform01() - 1.0;
    y = 2.0 * Uniform01() - 1.0;
    r2 = x * x + y * y;
  } while (r2 >= 1.0 || r2 == 0.0);
  const double scale = std::sqrt(-2.0 * std::log(r2) / r2);
  spare_normal_ = y * scale;
  has_spare_normal_ = true;
  return x * scale;
}

}  // namespace mimic::tools::simulate

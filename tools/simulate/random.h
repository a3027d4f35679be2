#pragma once
// Deterministic random numbers for the simulator.
//
// The engine is std::mt19937_64, whose output sequence the C++ standard fixes exactly; the
// distributions are implemented here from its raw 64-bit output, because the standard
// library's distributions (std::uniform_real_distribution, std::normal_distribution) may
// differ between implementations. Together with a fixed order of draws this makes the same
// scenario and seed give byte-identical datasets.
//
// Each consumer (a surface's texture, a frame's pixel noise, the IMU, the orientation sensor,
// the injected faults' draws) draws from its own stream, seeded by StreamSeed(seed, stream, index), so that changing how
// many numbers one consumer draws never changes another's, and frames can be rendered in any
// order.

#include <cstdint>
#include <random>

namespace mimic::tools::simulate {

// The streams of one simulation.
enum class RandomStream : std::uint64_t {
  kTexture = 1,      // index: surface
  kImageNoise = 2,   // index: camera frame
  kInertial = 3,     // index: 0
  kOrientation = 4,  // index: 0
  kRandomScenario = 5,  // a drawn scenario (random_scenario.h); index: RandomScenarioPart
  kFrameDrops = 6,      // faults.dropouts' random frame drops; index: camera frame
  kOccluderTexture = 7,  // faults.occluder's faces; index: face (occluder.h)
};

// A well-mixed seed for (seed, stream, index), via SplitMix64 (Steele et al. 2014), so that
// neighbouring indices give unrelated streams.
std::uint64_t StreamSeed(std::uint64_t seed, RandomStream stream, std::uint64_t index);

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t NextU64() { return engine_(); }
  // Uniform in [0, 1): the top 53 bits of the engine's output times 2^-53.
  double Uniform01();
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  // Log-uniform in [lo, hi] (lo > 0): sizes spread evenly over scales.
  double LogUniform(double lo, double hi);
  // Uniform integer in [lo, hi] (inclusive), by rejection (no modulo bias).
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi);
  // Standard normal by Marsaglia's polar method; the second value of each pair is kept for
  // the next call.
  double Normal();
  double Normal(double sigma) { return sigma * Normal(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace mimic::tools::simulate

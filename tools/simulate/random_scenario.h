#pragma once
// A whole scenario drawn from ranges (random_options.h): the room around the fixed start and
// screen, its textures, lighting and boxes, the image noise and exposure, the inertial unit's
// biases and yaw offset, and a walk that starts facing the screen and wanders as a person
// teaching a path would (random_walk.h), with floor-marker events. Deterministic per seed: the
// same options and seed give the same scenario on every platform (random.h).

#include <cstdint>

#include "tools/simulate/random.h"
#include "tools/simulate/random_options.h"
#include "tools/simulate/scenario.h"

namespace mimic::tools::simulate {

// The sub-streams of RandomStream::kRandomScenario, one per part, so that drawing one part
// differently never changes another.
enum class RandomScenarioPart : std::uint64_t {
  kRoom = 0,
  kBoxes = 1,
  kLook = 2,  // texture, lighting
  kSensors = 3,
  kWalk = 4,
  kRender = 5,  // image noise, exposure
};

inline std::uint64_t PartSeed(std::uint64_t seed, RandomScenarioPart part) {
  return StreamSeed(seed, RandomStream::kRandomScenario, static_cast<std::uint64_t>(part));
}

// Uniform in the interval; a whole number in it (both ends included).
inline double DrawIn(Rng& rng, const Interval& i) { return rng.Uniform(i.min, i.max); }
inline int DrawCount(Rng& rng, const Interval& i) {
  return static_cast<int>(rng.UniformInt(static_cast<std::int64_t>(i.min), static_cast<std::int64_t>(i.max)));
}

// The scene alone (room, texture, lighting, boxes; the default screen).
SceneOptions DrawScene(const RandomOptions& options, std::uint64_t seed);

// The scenario for `seed` (which is also its `seed`, the textures' and the noise's). Throws
// core::Error naming `source` (the file or flag the options came from) when the ranges leave
// no valid scenario (e.g. a walk that cannot start).
Scenario DrawScenario(const RandomOptions& options, std::uint64_t seed, const std::string& source);

}  // namespace mimic::tools::simulate

#pragma once
// Every random stream of a run, derived from the run's seed in one place:
// SeedFor(Stream::kDemo, seed, i) is demonstration attempt i's world reset.
// The mapping is what each stream was before the streams had names, so
// results are bit-identical to those of earlier versions; a new stream
// takes a formula whose values no other reaches for seeds below 1000.
//
// The presets in assets/presets.yaml were chosen on training seeds 0-2 and
// on the tuning scenes, kEvalCommand's 700000-700049 (agrl eval --seed 0);
// the held-out scenes (kHeldOut) and training seeds from 3 on were not
// looked at while choosing them, so the figures they give are out of sample.

#include <cstdint>

namespace agrl::base {

enum class Stream {
  kDemo,              ///< a training run's demonstrations: attempt i's world reset
  kTrainEpisode,      ///< training episode i's world reset
  kTrainer,           ///< the trainer's generator (replay sampling, exploration starts)
  kActorInit,         ///< the actor's initial weights
  kCriticInit,        ///< the critic's initial weights
  kCritic2Init,       ///< the second critic's initial weights (TD3)
  kExplorationNoise,  ///< the agent's exploration noise
  kEvaluation,        ///< training's evaluations: episode i's world reset
  kFinalVideo,        ///< final.mp4's episodes: episode i's world reset
  kEvalCommand,       ///< agrl eval --seed S: episode i's world reset (the tuning scenes)
  kHeldOut,           ///< agrl eval --eval-seed S, agrl experiment: the held-out scenes
  kRollout,           ///< agrl rollout --policy random: its actions
};

constexpr uint64_t SeedFor(Stream stream, uint64_t seed, uint64_t i = 0) {
  switch (stream) {
    case Stream::kDemo:
      return 500000 + seed * 1000 + i;
    case Stream::kTrainEpisode:
      return seed * 1000003 + i;
    case Stream::kTrainer:
      return seed * 7919 + 17 + i;
    case Stream::kActorInit:
      return seed * 2 + 1;
    case Stream::kCriticInit:
      return seed * 2 + 2;
    case Stream::kCritic2Init:
      return seed * 2 + 3;
    case Stream::kExplorationNoise:
      return seed * 2 + 4;
    case Stream::kEvaluation:
      return 900000 + seed * 1000 + i;
    case Stream::kFinalVideo:
      return 950000 + seed * 1000 + i;
    case Stream::kEvalCommand:
      return 700000 + seed + i;
    case Stream::kHeldOut:
      // Above every other stream's values (they stay below 2^40 for seeds
      // and indices below 2^20): no preset was chosen on these scenes.
      return (uint64_t{1} << 40) + seed * (uint64_t{1} << 20) + i;
    case Stream::kRollout:
      return seed * 7919 + 13 + i;
  }
  return 0;
}

}  // namespace agrl::base

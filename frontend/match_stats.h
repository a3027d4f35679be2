#pragma once
// Per-feature match statistics and the deletion rule of MonoSLAM (SceneLib
// delete_bad_features): after at least min_attempts_before_deletion attempts, a feature
// matched in fewer than min_success_ratio of them is deleted. Both numbers belong to the map
// manager (backend MapManagementOptions, 10 and 0.5); the frontend takes them as arguments so
// that it does not depend on the backend.

#include "frontend/active_search.h"

namespace mimic::frontend {

struct FeatureMatchStats {
  int attempts = 0;              // searches tried (matched or failed)
  int successes = 0;             // matched
  int consecutive_failures = 0;  // failed since the last match
  int not_tried = 0;             // selected but not searched (e.g. ellipse too large)
  // Frames in a row on which it was in view but its ellipse too large to search (reset when it
  // is searched); MapManagementOptions::retire_unsearchable_after_frames.
  int consecutive_unsearchable = 0;

  // Counts one search result; kNotTried leaves attempts and the failure run unchanged.
  void Record(MatchStatus status);
  // successes / attempts; 1 before any attempt (nothing speaks against the feature yet).
  double success_ratio() const;
};

bool ShouldDeleteFeature(const FeatureMatchStats& stats, int min_attempts_before_deletion,
                         double min_success_ratio);

}  // namespace mimic::frontend

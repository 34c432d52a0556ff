// The contact-state sequence of a demonstration from per-frame contact relations (thesis 3.5):
// a relation becomes the new state only when it has been seen in enough consecutive frames
// (vision noise makes contacts flicker at their tolerance) and the transition to it from the
// current state is possible (3.5.2: one relation's elements a proper subset of the other's).
// A relation that keeps being seen although the transition to it is impossible is accepted
// after a longer run and marked: the demonstration passed through a state too short for the
// camera, and the recognised sequence says so rather than freezing in the old state.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mitori/contact/detection.hpp"

namespace mitori::task_recognition {

struct TransitionFilterOptions {
  int min_frames = 3;        // consecutive frames before a possible transition is taken
  int override_frames = 10;  // ... before an impossible one is (0: never)
};

struct AcceptedState {
  contact::ContactRelation relation;
  uint64_t first_frame = 0;        // the frame its run started in
  bool after_impossible = false;   // reached by an impossible direct transition (see above)
};

struct FilterCounts {
  uint64_t frames = 0;
  uint64_t flicker_rejected = 0;     // runs shorter than min_frames
  uint64_t impossible_rejected = 0;  // frames of relations not reachable from the state
};

class TransitionFilter {
 public:
  explicit TransitionFilter(TransitionFilterOptions options = {});

  // The frame's relation; returns the new state when this frame completes a transition.
  std::optional<AcceptedState> add(const contact::ContactRelation& relation);

  const std::vector<AcceptedState>& states() const { return states_; }
  const FilterCounts& counts() const { return counts_; }

  // A relation's identity for the filter: its elements by type and features, sorted.
  static std::string signature(const contact::ContactRelation& relation);

 private:
  TransitionFilterOptions options_;
  std::vector<AcceptedState> states_;
  std::string current_;
  std::string candidate_;
  contact::ContactRelation candidate_relation_;
  uint64_t candidate_first_ = 0;
  int candidate_run_ = 0;
  FilterCounts counts_;
};

}  // namespace mitori::task_recognition

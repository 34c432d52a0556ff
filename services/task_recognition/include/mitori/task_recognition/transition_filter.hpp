// The contact-state sequence of a demonstration from per-frame contact relations (thesis 3.5):
// a relation becomes the new state only when it has been seen in enough of the recent frames
// (vision noise makes contacts flicker at their tolerance, so a vote over a short window rather
// than a run of identical frames) and the transition to it from the current state is possible
// (3.5.2: one relation's elements a proper subset of the other's).
// A relation that keeps being seen although the transition to it is impossible is accepted
// after a longer vote. When at most min_frames frames came between the old state's last
// sighting and the new one, whatever came between was too brief to be a state (as the world's truth counts them:
// elements that swap as a corner crosses an edge while the rest of the part stays on a face;
// a peg slid blind over the hole dropping in the moment it is over it). Otherwise the camera
// missed a state between, and it is the one the demonstration must have passed on the way:
// contacts cannot change from one set to another at once, those of the old state that the new
// one lacks break first, so it is the two relations' common elements (free, when they share
// none: the peg held aligned over the hole before it entered).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "mitori/contact/detection.hpp"

namespace mitori::task_recognition {

struct TransitionFilterOptions {
  int min_frames = 3;  // frames of the last `window` showing a relation before a possible transition is taken
  // ... of the last `override_window` before an impossible one is (0: never). Fewer than the
  // shortest real states have frames: a hexagonal peg's corner crossing the rim lasts 3-7
  // frames at 15 fps and is reached "impossibly" (its corner leaves the top face as two of its
  // edges start crossing the rim's, at one instant), and a frame of it often reads otherwise;
  // more than the vote for a possible one.
  int override_frames = 4;
  int window = 5;
  int override_window = 8;
  // The task model leaves out excursions shorter than this many frames (0: none left out); see
  // without_excursions().
  int excursion_frames = 8;
  std::string problem() const;  // empty when usable (each count at most its window, windows >= 1)
};

struct AcceptedState {
  contact::ContactRelation relation;
  uint64_t first_frame = 0;       // the first frame of the vote that took it
  bool after_impossible = false;  // reached from the state before through an implied one
  bool implied = false;           // not seen: the common elements of its neighbours (see above)
};

struct FilterCounts {
  uint64_t frames = 0;
  uint64_t flicker_rejected = 0;     // runs shorter than min_frames
  uint64_t impossible_rejected = 0;  // frames of relations not reachable from the state
};

class TransitionFilter {
 public:
  TransitionFilter() : TransitionFilter(TransitionFilterOptions{}) {}

  // Throws std::invalid_argument with options.problem().
  explicit TransitionFilter(TransitionFilterOptions options);

  // The frame's relation; returns the states this frame added: none, one, or an implied one and
  // the one seen.
  std::vector<AcceptedState> add(const contact::ContactRelation& relation);

  const std::vector<AcceptedState>& states() const { return states_; }
  const FilterCounts& counts() const { return counts_; }

  // A relation's identity for the filter: its elements by type and features, sorted.
  static std::string signature(const contact::ContactRelation& relation);

 private:
  struct Seen {
    std::string key;
    contact::ContactRelation relation;
    uint64_t frame;
  };
  void accept(AcceptedState state, const std::string& key, std::vector<AcceptedState>& added);

  TransitionFilterOptions options_;
  std::vector<AcceptedState> states_;
  std::string current_;
  uint64_t current_last_seen_ = 0;  // the last frame that showed the current state
  std::deque<Seen> recent_;         // the last max(window, override_window) frames
  std::string run_key_;             // the relation of the current run of identical frames
  int run_ = 0;
  FilterCounts counts_;
};

// The states without brief excursions: states that leave a state and come back to it within
// `max_frames` frames are no step of the task (the hand that lets go pulls the tracker off the
// part for a few frames; a contact flickers for longer than the vote), so they are dropped and
// the state before goes on. Returns the indices of the states kept, in order.
std::vector<size_t> without_excursions(const std::vector<AcceptedState>& states, uint64_t max_frames);

}  // namespace mitori::task_recognition

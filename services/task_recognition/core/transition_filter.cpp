#include "mitori/task_recognition/transition_filter.hpp"

#include <algorithm>
#include <stdexcept>

#include "mitori/contact/transitions.hpp"

namespace mitori::task_recognition {

std::string TransitionFilterOptions::problem() const {
  if (window < 1 || override_window < 1)
    return "windows must be >= 1 (window " + std::to_string(window) + ", override_window " +
           std::to_string(override_window) + ")";
  if (min_frames < 1 || min_frames > window)
    return "min_frames " + std::to_string(min_frames) + " must be in [1, window " + std::to_string(window) + "]";
  if (excursion_frames < 0) return "excursion_frames " + std::to_string(excursion_frames) + " must be >= 0";
  if (override_frames < 0 || override_frames > override_window)
    return "override_frames " + std::to_string(override_frames) + " must be in [0, override_window " +
           std::to_string(override_window) + "]";
  return {};
}

TransitionFilter::TransitionFilter(TransitionFilterOptions options) : options_(options) {
  if (const auto why = options_.problem(); !why.empty()) throw std::invalid_argument("transition filter: " + why);
}

std::string TransitionFilter::signature(const contact::ContactRelation& relation) {
  std::vector<std::string> parts;
  parts.reserve(relation.contacts.size());
  for (const auto& c : relation.contacts)
    parts.push_back(std::to_string(static_cast<int>(c.element.type)) + ":" + std::to_string(c.grasped_feature) + ":" +
                    std::to_string(c.environment_feature));
  std::sort(parts.begin(), parts.end());
  std::string out;
  for (const auto& p : parts) out += p + ";";
  return out.empty() ? "free" : out;
}

void TransitionFilter::accept(AcceptedState state, const std::string& key, std::vector<AcceptedState>& added) {
  current_last_seen_ = state.first_frame;
  states_.push_back(std::move(state));
  added.push_back(states_.back());
  current_ = key;
}

std::vector<AcceptedState> TransitionFilter::add(const contact::ContactRelation& relation) {
  const uint64_t frame = counts_.frames++;
  const std::string key = signature(relation);
  std::vector<AcceptedState> added;
  // Runs of identical frames, only to count flicker: a run that ends short of min_frames.
  if (key != run_key_) {
    if (run_ > 0 && run_ < options_.min_frames && run_key_ != current_) ++counts_.flicker_rejected;
    run_key_ = key;
    run_ = 0;
  }
  ++run_;
  if (states_.empty()) {  // the first frame's relation is where the demonstration starts
    accept({relation, frame, false, false}, key, added);
    return added;
  }
  recent_.push_back({key, relation, frame});
  while (recent_.size() > static_cast<size_t>(std::max(options_.window, options_.override_window))) recent_.pop_front();
  if (key == current_) {
    current_last_seen_ = frame;
    return added;
  }

  // The votes for this frame's relation, and where its vote began (its first frame in the
  // window). It wins when it has enough and more than the current state has in the same
  // window: a state the frames keep coming back to is not left for what flickers beside it.
  const auto wins = [&](int window, int needed, const Seen** first) {
    int n = 0, current = 0;
    const size_t from = recent_.size() > static_cast<size_t>(window) ? recent_.size() - static_cast<size_t>(window) : 0;
    for (size_t i = from; i < recent_.size(); ++i) {
      current += recent_[i].key == current_;
      if (recent_[i].key == key && n++ == 0) *first = &recent_[i];
    }
    return n >= needed && n > current;
  };
  const Seen* first = nullptr;
  const contact::ContactRelation& state = states_.back().relation;
  // A frame that shows nearly all of the current state's elements and nothing else still sees
  // that state, less completely (a corner the noise puts just outside the tolerance): for
  // whether what follows came straight after it. Not one that shows a few of them: a peg
  // held aligned over the mouth shows a corner or two on the top face in some frames.
  const bool possible = contact::transition_possible(state, relation);
  const size_t missing = std::max<size_t>(1, state.contacts.size() / 4);
  if (possible && !relation.contacts.empty() && relation.contacts.size() < state.contacts.size() &&
      relation.contacts.size() + missing >= state.contacts.size())
    current_last_seen_ = frame;
  if (possible) {
    if (!wins(options_.window, options_.min_frames, &first)) return added;
    const Seen taken = *first;
    accept({taken.relation, taken.frame, false, false}, key, added);
    recent_.clear();
    return added;
  }
  ++counts_.impossible_rejected;
  if (options_.override_frames == 0 || !wins(options_.override_window, options_.override_frames, &first)) return added;
  const Seen taken = *first;
  // The implied state: the elements the two relations share, as they are in the old state.
  // Not the alternatives of a singular contact (a corner on the rim touches the top face or
  // the wall): one of them held, and which one the new state keeps says nothing.
  contact::ContactRelation common;
  for (const auto& c : state.contacts)
    for (const auto& d : relation.contacts)
      if (c.singular_group < 0 && d.singular_group < 0 && c.element.type == d.element.type &&
          c.grasped_feature == d.grasped_feature && c.environment_feature == d.environment_feature) {
        common.contacts.push_back(c);
        break;
      }
  // Where the implied state began: between the two, at the frame before the new one's vote.
  // When no more than min_frames frames came between the old state's last sighting and the
  // new one's vote, nothing between them lasted long enough to be a state (the world's truth
  // leaves out what lasts under kMinDwellS, about as many frames; and while contacts change
  // fast, the camera's frames are often neither state): a passage. A corner of the peg crossing the
  // edge of a chamfer or the rim while the rest of it lies on the top face, so that elements
  // swap at one instant; or the peg slid blind over the hole, dropping in the moment it is
  // over it, aligned for no time at all (rim -> in the hole: singular maintaining to
  // constraining). Not one of the task's states. With a gap, the frames between showed
  // something else for long enough: the state the two share, e.g. free when the peg was held
  // aligned over the hole and the camera did not make it out.
  const bool passage = taken.frame <= current_last_seen_ + 1 + static_cast<uint64_t>(options_.min_frames);
  if (!passage) accept({common, taken.frame > 0 ? taken.frame - 1 : 0, false, true}, signature(common), added);
  accept({taken.relation, taken.frame, true, false}, key, added);
  recent_.clear();
  return added;
}

std::vector<size_t> without_excursions(const std::vector<AcceptedState>& states, uint64_t max_frames) {
  std::vector<size_t> kept;
  for (size_t i = 0; i < states.size(); ++i) {
    // Back to a state kept earlier, soon after leaving it: drop what came between (the state
    // itself goes on, so it is not added again).
    const std::string key = TransitionFilter::signature(states[i].relation);
    bool returned = false;
    for (size_t k = kept.size(); k-- > 1 && !returned;) {
      const auto& left = states[kept[k]];  // the first state after the one returned to
      if (states[i].first_frame - left.first_frame >= max_frames) break;
      if (TransitionFilter::signature(states[kept[k - 1]].relation) == key) {
        kept.resize(k);
        returned = true;
      }
    }
    if (!returned) kept.push_back(i);
  }
  return kept;
}

}  // namespace mitori::task_recognition

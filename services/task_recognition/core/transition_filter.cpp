#include "mitori/task_recognition/transition_filter.hpp"

#include <algorithm>

#include "mitori/contact/transitions.hpp"

namespace mitori::task_recognition {

TransitionFilter::TransitionFilter(TransitionFilterOptions options) : options_(options) {}

std::string TransitionFilter::signature(const contact::ContactRelation& relation) {
  std::vector<std::string> parts;
  parts.reserve(relation.contacts.size());
  for (const auto& c : relation.contacts)
    parts.push_back(std::to_string(static_cast<int>(c.element.type)) + ":" + std::to_string(c.grasped_feature) +
                    ":" + std::to_string(c.environment_feature));
  std::sort(parts.begin(), parts.end());
  std::string out;
  for (const auto& p : parts) out += p + ";";
  return out.empty() ? "free" : out;
}

std::optional<AcceptedState> TransitionFilter::add(const contact::ContactRelation& relation) {
  const uint64_t frame = counts_.frames++;
  const std::string key = signature(relation);
  if (states_.empty()) {  // the first frame's relation is where the demonstration starts
    states_.push_back({relation, frame, false});
    current_ = key;
    return states_.back();
  }
  if (key == current_) {
    if (candidate_run_ > 0 && candidate_run_ < options_.min_frames) ++counts_.flicker_rejected;
    candidate_.clear();
    candidate_run_ = 0;
    return std::nullopt;
  }
  if (key != candidate_) {
    if (candidate_run_ > 0 && candidate_run_ < options_.min_frames) ++counts_.flicker_rejected;
    candidate_ = key;
    candidate_relation_ = relation;
    candidate_first_ = frame;
    candidate_run_ = 0;
  }
  ++candidate_run_;
  const bool possible = contact::transition_possible(states_.back().relation, candidate_relation_);
  if (!possible) ++counts_.impossible_rejected;
  const bool long_enough = candidate_run_ >= options_.min_frames;
  const bool overridden = options_.override_frames > 0 && candidate_run_ >= options_.override_frames;
  if (!long_enough || (!possible && !overridden)) return std::nullopt;
  states_.push_back({candidate_relation_, candidate_first_, !possible});
  current_ = candidate_;
  candidate_.clear();
  candidate_run_ = 0;
  return states_.back();
}

}  // namespace mitori::task_recognition

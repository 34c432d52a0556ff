#include "mitori/task_recognition/recognizer.hpp"

#include <algorithm>
#include <set>
#include <tuple>

namespace mitori::task_recognition {

namespace {

// Every element of `first` (by type and features) is also in `exact`.
bool keeps_all(const contact::ContactRelation& first, const contact::ContactRelation& exact) {
  std::set<std::tuple<int, int, int>> found;
  for (const auto& c : exact.contacts)
    found.emplace(static_cast<int>(c.element.type), c.grasped_feature, c.environment_feature);
  return std::all_of(first.contacts.begin(), first.contacts.end(), [&](const contact::DetectedContact& c) {
    return found.count({static_cast<int>(c.element.type), c.grasped_feature, c.environment_feature}) > 0;
  });
}

}  // namespace

Recognizer::Recognizer(const contact::Polyhedron& grasped, const contact::Polyhedron& environment,
                       RecognizerOptions options)
    : grasped_(grasped), environment_(environment), options_(options), filter_(options.filter) {}

void Recognizer::reset() {
  filter_ = TransitionFilter(options_.filter);
  recent_.clear();
  state_poses_.clear();
}

RecognizedFrame Recognizer::add(const Eigen::Isometry3d& world_T_grasped, const Eigen::Isometry3d& world_T_environment,
                                uint64_t seq) {
  RecognizedFrame out;
  out.measured =
      contact::detect_contacts(grasped_, world_T_grasped, environment_, world_T_environment, options_.contact_tolerance_m);
  out.correction = correct_pose(out.measured, grasped_, world_T_grasped, environment_, world_T_environment);
  out.exact = contact::detect_contacts(grasped_, out.correction.world_T_grasped, environment_, world_T_environment,
                                       kExactToleranceM);
  // A correction that lost an element of the measured relation did not converge onto it: the
  // measured relation is the better guess.
  if (!keeps_all(out.measured, out.exact)) out.exact = out.measured;
  recent_.push_back({filter_.counts().frames, seq, out.correction.world_T_grasped});
  const auto keep = static_cast<size_t>(std::max(options_.filter.min_frames, options_.filter.override_frames)) + 1;
  while (recent_.size() > keep) recent_.pop_front();
  out.new_state = filter_.add(out.exact);
  if (out.new_state) {
    const auto began = std::find_if(recent_.begin(), recent_.end(),
                                    [&](const Recent& r) { return r.filter_frame == out.new_state->first_frame; });
    const Recent& record = began != recent_.end() ? *began : recent_.back();
    state_poses_.push_back(record.world_T_grasped);
    out.new_state_began_seq = record.seq;
  }
  return out;
}

}  // namespace mitori::task_recognition

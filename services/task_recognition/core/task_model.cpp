#include "mitori/task_recognition/task_model.hpp"

#include <stdexcept>

namespace mitori::task_recognition {

TaskModel build_task_model(const std::vector<AcceptedState>& states, const std::vector<Eigen::Isometry3d>& poses) {
  if (states.size() != poses.size())
    throw std::invalid_argument("build_task_model: " + std::to_string(states.size()) + " states but " +
                                std::to_string(poses.size()) + " poses");
  TaskModel model;
  model.states.reserve(states.size());
  for (size_t i = 0; i < states.size(); ++i) {
    RecognisedState next{states[i].relation,
                         contact::analyze_relation(states[i].relation),
                         poses[i],
                         states[i].first_frame,
                         states[i].after_impossible,
                         states[i].implied};
    // One state seen less and more completely: nested relations that allow the same motions
    // (a peg entering the hole touches all four rim corners with its faces, but a tenth of a
    // degree of tilt in the pose shows only half of them for a few frames). No step of the
    // task lies between them; the fuller relation is the state, from where the first began.
    if (!model.states.empty()) {
      auto& last = model.states.back();
      const auto a = contact::state_dofs(last.analysis), b = contact::state_dofs(next.analysis);
      if (a.translation == b.translation && a.rotation == b.rotation &&
          contact::transition_possible(last.relation, next.relation)) {
        if (next.relation.contacts.size() > last.relation.contacts.size()) {
          last.relation = std::move(next.relation);
          last.analysis = std::move(next.analysis);
        }
        continue;
      }
    }
    model.states.push_back(std::move(next));
  }
  for (size_t i = 0; i + 1 < model.states.size(); ++i) {
    const auto& a = model.states[i];
    const auto& b = model.states[i + 1];
    model.transitions.push_back(
        {i, i + 1,
         contact::plan_transition(a.relation, a.analysis, b.relation, b.analysis,
                                  contact::DemonstratedMotion{a.environment_T_grasped, b.environment_T_grasped})});
  }
  return model;
}

}  // namespace mitori::task_recognition

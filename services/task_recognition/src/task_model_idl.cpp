#include "task_model_idl.hpp"

#include <algorithm>
#include <cstdint>
#include <span>

#include "mitori/idl/geometry.hpp"

namespace mitori::task_recognition {

namespace {

uint32_t feature_id(int feature) {
  return feature >= 0 ? static_cast<uint32_t>(feature) : UINT32_MAX;  // UINT32_MAX: none
}

uint8_t count(int n) { return static_cast<uint8_t>(std::clamp(n, 0, 255)); }

mitori_task_ContactType to_idl(contact::ContactType t) {
  switch (t) {
    case contact::ContactType::kVertexFace: return mitori_task_CONTACT_VERTEX_FACE;
    case contact::ContactType::kFaceVertex: return mitori_task_CONTACT_FACE_VERTEX;
    case contact::ContactType::kEdgeEdge: return mitori_task_CONTACT_EDGE_EDGE;
  }
  return mitori_task_CONTACT_VERTEX_FACE;
}

}  // namespace

mitori_task_ContactElement to_idl(const contact::DetectedContact& c) {
  mitori_task_ContactElement e{};
  e.type = to_idl(c.element.type);
  e.grasped_feature_id = feature_id(c.grasped_feature);
  e.environment_feature_id = feature_id(c.environment_feature);
  e.point_m = idl::to_idl(c.element.point);
  e.normal = idl::to_idl(c.element.normal);
  e.edge_grasped = idl::to_idl(c.element.edge_grasped);
  e.edge_environment = idl::to_idl(c.element.edge_environment);
  return e;
}

mitori_task_DofCounts to_idl(const contact::DofCounts& d) {
  return {count(d.maintaining), count(d.detaching), count(d.constraining)};
}

mitori_task_SubSkillKind to_idl(contact::SubSkill s) {
  using contact::SubSkill;
  switch (s) {
    case SubSkill::kNone: return mitori_task_SKILL_NONE;
    case SubSkill::kMakeContactTranslation: return mitori_task_SKILL_MAKE_CONTACT_TRANSLATION;
    case SubSkill::kMakeContactRotation: return mitori_task_SKILL_MAKE_CONTACT_ROTATION;
    case SubSkill::kSlideTranslation: return mitori_task_SKILL_SLIDE_TRANSLATION;
    case SubSkill::kSlideRotation: return mitori_task_SKILL_SLIDE_ROTATION;
    case SubSkill::kSingularMaintainingToConstraining: return mitori_task_SKILL_SINGULAR_MAINTAINING_TO_CONSTRAINING;
    case SubSkill::kSingularDetachingToConstraining: return mitori_task_SKILL_SINGULAR_DETACHING_TO_CONSTRAINING;
    case SubSkill::kSingularMaintainingToDetaching: return mitori_task_SKILL_SINGULAR_MAINTAINING_TO_DETACHING;
    case SubSkill::kDetach: return mitori_task_SKILL_DETACH;
  }
  return mitori_task_SKILL_NONE;
}

mitori_task_Transition to_idl(const RecognisedTransition& t) {
  mitori_task_Transition out{};
  out.from_state = static_cast<uint32_t>(t.from_state);
  out.to_state = static_cast<uint32_t>(t.to_state);
  out.sub_skill = to_idl(t.plan.sub_skill);
  out.direction = idl::to_idl(t.plan.direction);
  out.rotation_axis = idl::to_idl(t.plan.rotation_axis);
  out.axis_point_m = idl::to_idl(t.plan.axis_point_m);
  return out;
}

bool to_idl(const contact::ContactRelation& relation, const contact::RelationAnalysis& analysis,
            AnalysisStorage& storage, mitori_task_ContactAnalysis& out) {
  const size_t n = std::min<size_t>(relation.contacts.size(), mitori_task_MAX_CONTACT_ELEMENTS);
  storage.elements.clear();
  for (size_t i = 0; i < n; ++i) storage.elements.push_back(to_idl(relation.contacts[i]));
  out = {};
  idl::borrow_sequence(out.elements, std::span<mitori_task_ContactElement>(storage.elements));
  out.translation = to_idl(analysis.dofs.translation);
  out.rotation = to_idl(analysis.dofs.rotation);
  out.motion = to_idl(analysis.dofs.motion);
  out.singular = analysis.singular;
  return n == relation.contacts.size();
}

bool to_idl(const TaskModel& model, TaskModelStorage& storage, mitori_task_TaskModel& out) {
  const size_t n = std::min<size_t>(model.states.size(), mitori_task_MAX_TASK_STATES);
  bool complete = n == model.states.size();
  // Sized first, filled after: the analyses point into storage.states, which must not move.
  storage.states.assign(n, {});
  storage.analyses.assign(n, {});
  for (size_t i = 0; i < n; ++i)
    if (!to_idl(model.states[i].relation, model.states[i].analysis, storage.states[i], storage.analyses[i]))
      complete = false;
  storage.poses.clear();
  for (size_t i = 0; i < n; ++i)
    storage.poses.push_back({idl::to_idl(model.states[i].world_T_grasped), model.states[i].first_frame});
  storage.transitions.clear();
  for (const auto& t : model.transitions)
    if (t.to_state < n) storage.transitions.push_back(to_idl(t));
  idl::borrow_sequence(out.states, std::span<mitori_task_ContactAnalysis>(storage.analyses));
  idl::borrow_sequence(out.transitions, std::span<mitori_task_Transition>(storage.transitions));
  idl::borrow_sequence(out.state_poses, std::span<mitori_task_StatePose>(storage.poses));
  return complete;
}

}  // namespace mitori::task_recognition

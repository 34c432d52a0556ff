#include "mitori/bridge/task.hpp"

#include <algorithm>
#include <cstdint>
#include <span>

#include "mitori/bridge/geometry.hpp"
#include "mitori/bridge/skill.hpp"
#include "enum_table.hpp"

namespace mitori::bridge {

namespace {

// The geometry conversions beside this file's own overloads, which would hide them.
using bridge::from_idl;
using bridge::to_idl;

constexpr std::pair<contact::ContactType, mitori_task_ContactType> kContactTypes[] = {
    {contact::ContactType::kVertexFace, mitori_task_CONTACT_VERTEX_FACE},
    {contact::ContactType::kFaceVertex, mitori_task_CONTACT_FACE_VERTEX},
    {contact::ContactType::kEdgeEdge, mitori_task_CONTACT_EDGE_EDGE},
};

mitori_task_ContactType to_idl(contact::ContactType t) {
  return idl_of(kContactTypes, t).value_or(mitori_task_CONTACT_VERTEX_FACE);
}
contact::ContactType from_idl(mitori_task_ContactType t) {
  return core_of(kContactTypes, t).value_or(contact::ContactType::kVertexFace);
}

constexpr uint32_t kNoFeature = UINT32_MAX;

uint32_t feature_id(int feature) { return feature >= 0 ? static_cast<uint32_t>(feature) : kNoFeature; }
int feature(uint32_t id) { return id == kNoFeature ? -1 : static_cast<int>(id); }

uint8_t count(int n) { return static_cast<uint8_t>(std::clamp(n, 0, 255)); }

contact::ContactRelation from_idl(const mitori_task_ContactAnalysis& a) {
  contact::ContactRelation r;
  for (uint32_t i = 0; i < a.elements._length; ++i) {
    const auto& e = a.elements._buffer[i];
    contact::DetectedContact c;
    c.element.type = from_idl(e.type);
    c.element.point = from_idl(e.point_m);
    c.element.normal = from_idl(e.normal);
    c.element.edge_grasped = from_idl(e.edge_grasped);
    c.element.edge_environment = from_idl(e.edge_environment);
    c.grasped_feature = feature(e.grasped_feature_id);
    c.environment_feature = feature(e.environment_feature_id);
    c.singular_group = a.singular ? 0 : -1;
    r.contacts.push_back(c);
  }
  return r;
}

}  // namespace

mitori_task_ContactElement to_idl(const contact::DetectedContact& c) {
  mitori_task_ContactElement e{};
  e.type = to_idl(c.element.type);
  e.grasped_feature_id = feature_id(c.grasped_feature);
  e.environment_feature_id = feature_id(c.environment_feature);
  e.point_m = to_idl(c.element.point);
  e.normal = to_idl(c.element.normal);
  e.edge_grasped = to_idl(c.element.edge_grasped);
  e.edge_environment = to_idl(c.element.edge_environment);
  return e;
}

mitori_task_DofCounts to_idl(const contact::DofCounts& d) {
  return {count(d.maintaining), count(d.detaching), count(d.constraining)};
}

mitori_task_Transition to_idl(const task_recognition::RecognisedTransition& t) {
  mitori_task_Transition out{};
  out.from_state = static_cast<uint32_t>(t.from_state);
  out.to_state = static_cast<uint32_t>(t.to_state);
  out.sub_skill = to_idl(t.plan.sub_skill);
  out.direction = to_idl(t.plan.direction);
  out.rotation_axis = to_idl(t.plan.rotation_axis);
  out.axis_point_m = to_idl(t.plan.axis_point_m);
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

bool to_idl(const task_recognition::TaskModel& model, TaskModelStorage& storage, mitori_task_TaskModel& out) {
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
    storage.poses.push_back({to_idl(model.states[i].environment_T_grasped), model.states[i].first_frame});
  storage.transitions.clear();
  for (const auto& t : model.transitions)
    if (t.to_state < n) storage.transitions.push_back(to_idl(t));
  idl::borrow_sequence(out.states, std::span<mitori_task_ContactAnalysis>(storage.analyses));
  idl::borrow_sequence(out.transitions, std::span<mitori_task_Transition>(storage.transitions));
  idl::borrow_sequence(out.state_poses, std::span<mitori_task_StatePose>(storage.poses));
  return complete;
}

planner::DemonstratedTask from_idl(const mitori_task_TaskModel& m) {
  planner::DemonstratedTask t;
  const bool posed = m.state_poses._length == m.states._length;
  for (uint32_t i = 0; i < m.states._length; ++i) {
    planner::DemonstratedState s{from_idl(m.states._buffer[i]), std::nullopt};
    if (posed) s.pose = from_idl(m.state_poses._buffer[i].environment_T_grasped);
    t.states.push_back(std::move(s));
  }
  for (uint32_t i = 0; i < m.transitions._length; ++i) {
    const auto& tr = m.transitions._buffer[i];
    planner::DemonstratedTransition d;
    d.from_state = tr.from_state;
    d.to_state = tr.to_state;
    d.plan.sub_skill = from_idl(tr.sub_skill).value_or(contact::SubSkill::kNone);
    d.plan.direction = from_idl(tr.direction);
    d.plan.rotation_axis = from_idl(tr.rotation_axis);
    d.plan.axis_point_m = from_idl(tr.axis_point_m);
    t.transitions.push_back(d);
  }
  return t;
}

}  // namespace mitori::bridge

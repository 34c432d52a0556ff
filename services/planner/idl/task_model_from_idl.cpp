#include "task_model_from_idl.hpp"

#include "mitori/idl/geometry.hpp"
#include "skill_command_idl.hpp"

namespace mitori::planner {

namespace {

contact::ContactType from_idl(mitori_task_ContactType t) {
  switch (t) {
    case mitori_task_CONTACT_FACE_VERTEX: return contact::ContactType::kFaceVertex;
    case mitori_task_CONTACT_EDGE_EDGE: return contact::ContactType::kEdgeEdge;
    default: return contact::ContactType::kVertexFace;
  }
}

int feature(uint32_t id) { return id == UINT32_MAX ? -1 : static_cast<int>(id); }

contact::ContactRelation from_idl(const mitori_task_ContactAnalysis& a) {
  contact::ContactRelation r;
  for (uint32_t i = 0; i < a.elements._length; ++i) {
    const auto& e = a.elements._buffer[i];
    contact::DetectedContact c;
    c.element.type = from_idl(e.type);
    c.element.point = idl::from_idl(e.point_m);
    c.element.normal = idl::from_idl(e.normal);
    c.element.edge_grasped = idl::from_idl(e.edge_grasped);
    c.element.edge_environment = idl::from_idl(e.edge_environment);
    c.grasped_feature = feature(e.grasped_feature_id);
    c.environment_feature = feature(e.environment_feature_id);
    c.singular_group = a.singular ? 0 : -1;
    r.contacts.push_back(c);
  }
  return r;
}

}  // namespace

DemonstratedTask from_idl(const mitori_task_TaskModel& m) {
  DemonstratedTask t;
  const bool posed = m.state_poses._length == m.states._length;
  for (uint32_t i = 0; i < m.states._length; ++i) {
    DemonstratedState s{from_idl(m.states._buffer[i]), std::nullopt};
    if (posed) s.pose = idl::from_idl(m.state_poses._buffer[i].environment_T_grasped);
    t.states.push_back(std::move(s));
  }
  for (uint32_t i = 0; i < m.transitions._length; ++i) {
    const auto& tr = m.transitions._buffer[i];
    DemonstratedTransition d;
    d.from_state = tr.from_state;
    d.to_state = tr.to_state;
    d.plan.sub_skill = planner::from_idl(tr.sub_skill);
    d.plan.direction = idl::from_idl(tr.direction);
    d.plan.rotation_axis = idl::from_idl(tr.rotation_axis);
    d.plan.axis_point_m = idl::from_idl(tr.axis_point_m);
    t.transitions.push_back(d);
  }
  return t;
}

}  // namespace mitori::planner

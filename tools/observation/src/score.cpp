#include "mitori/observation/score.hpp"

#include <algorithm>
#include <cmath>

#include "mitori/contact/solid.hpp"
#include "mitori/contact/transitions.hpp"
#include "mitori/world/truth.hpp"

namespace mitori::observation {

namespace {

std::string name_of(const contact::ContactRelation& relation, const contact::RelationAnalysis& analysis) {
  if (relation.contacts.empty()) return "free";
  int counts[3] = {0, 0, 0};
  for (const auto& c : relation.contacts) ++counts[static_cast<int>(c.element.type)];
  static constexpr const char* kTypes[3] = {"vertex-face", "face-vertex", "edge-edge"};
  std::string out;
  for (int i = 0; i < 3; ++i)
    if (counts[i] > 0) out += (out.empty() ? "" : " + ") + std::to_string(counts[i]) + " " + kTypes[i];
  return out + " (" + world::dof_signature(contact::state_dofs(analysis), analysis.singular) + ")";
}

// How a turn of the grasped model onto itself renumbers its features: vertex, face (patch) and
// edge index maps. Empty maps: the turn is not a symmetry of the model.
struct FeatureMap {
  std::vector<int> vertex, face, edge;
};

FeatureMap feature_map(const contact::Polyhedron& model, const Eigen::Isometry3d& turn) {
  FeatureMap m;
  for (const auto& p : model.vertices) {
    int found = -1;
    for (size_t j = 0; j < model.vertices.size(); ++j)
      if ((turn * p - model.vertices[j]).norm() < 1e-7) found = static_cast<int>(j);
    if (found < 0) return {};
    m.vertex.push_back(found);
  }
  for (const auto& f : model.faces) {
    int found = -1;
    for (size_t j = 0; j < model.faces.size(); ++j)
      if ((turn.linear() * f.normal - model.faces[j].normal).norm() < 1e-7 &&
          std::abs((turn.linear() * f.normal).dot(turn * model.vertices[static_cast<size_t>(f.vertices.front())]) -
                   model.faces[j].offset) < 1e-7)
        found = model.face_patch[j];
    if (found < 0) return {};
    m.face.push_back(found);
  }
  for (const auto& e : model.edges) {
    int found = -1;
    for (size_t j = 0; j < model.edges.size(); ++j) {
      const auto& o = model.edges[j];
      const int a = m.vertex[static_cast<size_t>(e.a)], b = m.vertex[static_cast<size_t>(e.b)];
      if ((o.a == a && o.b == b) || (o.a == b && o.b == a)) found = static_cast<int>(j);
    }
    if (found < 0) return {};
    m.edge.push_back(found);
  }
  return m;
}

// The relation's signature (its elements by type and features) with the grasped model's
// features renumbered by `grasped` and the environment's by `environment` (null: as they are).
// The alternatives of a singular contact (a corner on a corner: on this face or on that one)
// are named by their type only: which of them detection lists depends on where within a tenth
// of a millimetre the corners stand, not on the state.
std::string comparable_signature(const contact::ContactRelation& relation, const FeatureMap* grasped,
                                 const FeatureMap* environment) {
  contact::ContactRelation r = relation;
  for (auto& c : r.contacts) {
    if (c.singular_group >= 0) {
      c.grasped_feature = -1;
      c.environment_feature = -1;
      continue;
    }
    const auto g = static_cast<size_t>(c.grasped_feature), e = static_cast<size_t>(c.environment_feature);
    switch (c.element.type) {
      case contact::ContactType::kVertexFace:
        if (grasped) c.grasped_feature = grasped->vertex.at(g);
        if (environment) c.environment_feature = environment->face.at(e);
        break;
      case contact::ContactType::kFaceVertex:
        if (grasped) c.grasped_feature = grasped->face.at(g);
        if (environment) c.environment_feature = environment->vertex.at(e);
        break;
      case contact::ContactType::kEdgeEdge:
        if (grasped) c.grasped_feature = grasped->edge.at(g);
        if (environment) c.environment_feature = environment->edge.at(e);
        break;
    }
  }
  return task_recognition::TransitionFilter::signature(r);
}

// A model's motions onto itself, as feature renumberings.
std::vector<FeatureMap> feature_maps(const contact::Polyhedron& model) {
  std::vector<FeatureMap> maps;
  for (const auto& s : contact::symmetries(model)) {
    auto map = feature_map(model, s);
    if (!map.vertex.empty()) maps.push_back(std::move(map));
  }
  return maps;
}

void describe(const task_recognition::TaskModel& model, std::vector<std::string>& states,
              std::vector<std::string>& skills) {
  for (const auto& s : model.states) states.push_back(name_of(s.relation, s.analysis));
  for (const auto& t : model.transitions) skills.emplace_back(contact::to_string(t.plan.sub_skill));
}

}  // namespace

std::string state_name(const contact::ContactRelation& relation) {
  return name_of(relation,
                 relation.contacts.empty() ? contact::RelationAnalysis{} : contact::analyze_relation(relation));
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

PoseError pose_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth,
                     const std::vector<Eigen::Isometry3d>& symmetries) {
  const auto error = [&](const Eigen::Isometry3d& e) {
    return PoseError{
        (e.translation() - truth.translation()).norm() * 1e3,
        std::abs(Eigen::AngleAxisd(Eigen::Matrix3d(truth.linear().transpose() * e.linear())).angle()) * 180.0 / M_PI};
  };
  PoseError best = error(estimate);
  for (const auto& s : symmetries) {
    const PoseError e = error(estimate * s);
    if (e.position_mm + e.angle_deg < best.position_mm + best.angle_deg) best = e;
  }
  return best;
}

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  p.p50 = v[v.size() / 2];
  p.p99 = v[std::min(v.size() - 1, static_cast<size_t>(0.99 * static_cast<double>(v.size())))];
  return p;
}

RunScore score_run(const RunResult& run, const world::PegInHoleModels& models) {
  RunScore s;
  describe(run.recognised, s.recognised_states, s.recognised_skills);
  describe(run.truth, s.true_states, s.true_skills);
  // A state is the truth's when motions of the models onto themselves make their elements the
  // same: the square peg turned a quarter or end for end is the same peg, and the block turned
  // a quarter the same block, their features numbered otherwise. A camera cannot tell them
  // apart, so the search may settle on any; the task model is as good in each.
  const auto peg_maps = feature_maps(models.peg), block_maps = feature_maps(models.block);
  const auto same = contact::symmetries(models.peg);
  for (const auto& st : run.truth.states)
    s.true_elements.push_back(comparable_signature(st.relation, nullptr, nullptr));
  for (size_t i = 0; i < run.recognised.states.size(); ++i) {
    const auto& relation = run.recognised.states[i].relation;
    std::string shown = comparable_signature(relation, nullptr, nullptr);
    for (const auto& peg_map : peg_maps)
      for (const auto& block_map : block_maps)
        if (i < s.true_elements.size() && comparable_signature(relation, &peg_map, &block_map) == s.true_elements[i])
          shown = s.true_elements[i];
    s.recognised_elements.push_back(shown);
  }
  s.elements_match = s.recognised_elements == s.true_elements;
  s.states_match = s.elements_match && s.recognised_skills == s.true_skills;
  std::vector<double> raw_mm, raw_deg, corrected_mm, corrected_deg, block_mm, perception_ms, recognition_ms;
  size_t demo_frames = 0, seen = 0;
  for (const auto& f : run.frames) {
    if (f.phase != "empty") perception_ms.push_back(f.perception_ms);
    if (f.corrected_peg) recognition_ms.push_back(f.recognition_ms);
    if (f.block) block_mm.push_back(pose_error(f.block->fit.world_T_model, f.true_block).position_mm);
    if (f.t_s < 0) continue;
    ++demo_frames;
    seen += f.peg.has_value();
    if (!f.true_contact || !f.corrected_peg || !f.corrected_by_contacts) continue;
    const auto raw = pose_error(f.peg->fit.world_T_model, f.true_peg, same);
    const auto corrected = pose_error(*f.corrected_peg, f.true_peg, same);
    raw_mm.push_back(raw.position_mm);
    raw_deg.push_back(raw.angle_deg);
    corrected_mm.push_back(corrected.position_mm);
    corrected_deg.push_back(corrected.angle_deg);
  }
  s.contact_frames = raw_mm.size();
  s.raw = {median(raw_mm), median(raw_deg)};
  s.corrected = {median(corrected_mm), median(corrected_deg)};
  s.block_mm = median(block_mm);
  s.peg_seen = demo_frames > 0 ? static_cast<double>(seen) / static_cast<double>(demo_frames) : 0.0;
  s.perception_ms = percentiles(perception_ms);
  s.recognition_ms = percentiles(recognition_ms);
  return s;
}

void ScoreSummary::add(const RunScore& s) {
  ++runs;
  matches += s.states_match;
  element_matches += s.elements_match;
  raw_mm.push_back(s.raw.position_mm);
  raw_deg.push_back(s.raw.angle_deg);
  corrected_mm.push_back(s.corrected.position_mm);
  corrected_deg.push_back(s.corrected.angle_deg);
  perception_p50.push_back(s.perception_ms.p50);
  perception_p99.push_back(s.perception_ms.p99);
  recognition_p50.push_back(s.recognition_ms.p50);
}

}  // namespace mitori::observation

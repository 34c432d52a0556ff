#include "analyze.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "mitori/contact/detection.hpp"
#include "mitori/contact/motion_dofs.hpp"
#include "mitori/contact/transitions.hpp"

namespace mitori::tools {

namespace {

using nlohmann::json;

// A bad input, with the JSON path of the field at fault.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const json& field(const json& obj, const std::string& key, const std::string& path) {
  if (!obj.is_object()) throw InputError(path + ": expected an object");
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError(path + "." + key + ": missing");
  return *it;
}

Eigen::Vector3d vec3(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 3) throw InputError(path + ": expected [x, y, z]");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    const auto& x = v[static_cast<size_t>(i)];
    if (!x.is_number()) throw InputError(path + "[" + std::to_string(i) + "]: expected a number");
    out(i) = x.get<double>();
  }
  if (!out.allFinite()) throw InputError(path + ": not finite");
  return out;
}

contact::ContactElement element(const json& c, const std::string& path) {
  const auto& type = field(c, "type", path);
  if (!type.is_string()) throw InputError(path + ".type: expected a string");
  contact::ContactElement e;
  const std::string t = type.get<std::string>();
  if (t == "vertex-face") {
    e.type = contact::ContactType::kVertexFace;
  } else if (t == "face-vertex") {
    e.type = contact::ContactType::kFaceVertex;
  } else if (t == "edge-edge") {
    e.type = contact::ContactType::kEdgeEdge;
  } else {
    throw InputError(path + ".type: unknown contact type '" + t + "' (vertex-face, face-vertex, edge-edge)");
  }
  e.point = vec3(field(c, "point", path), path + ".point");
  e.normal = vec3(field(c, "normal", path), path + ".normal");
  const double len = e.normal.norm();
  if (len < 1e-12) throw InputError(path + ".normal: zero vector");
  // Normals are directions: accept any length, analyse the unit vector.
  e.normal /= len;
  if (e.type == contact::ContactType::kEdgeEdge) {
    e.edge_grasped = vec3(field(c, "edge1", path), path + ".edge1");
    e.edge_environment = vec3(field(c, "edge2", path), path + ".edge2");
  }
  if (auto problem = contact::element_problem(e)) throw InputError(path + ": " + *problem);
  return e;
}

json counts(const contact::DofCounts& d) {
  return {{"maintaining", d.maintaining}, {"detaching", d.detaching}, {"constraining", d.constraining}};
}

json analysis_json(const contact::MotionAnalysis& m) {
  return {{"translation", counts(m.translation)},
          {"rotation", counts(m.rotation)},
          {"axes", {{"type1", m.axes.type1}, {"type2", m.axes.type2}, {"type3", m.axes.type3}}},
          {"motion", counts(m.motion)},
          // Singular contacts (a convex vertex on a convex vertex or edge) are recognised from
          // the models; a bare list of contact elements is analysed as non-singular.
          {"singular", false}};
}

Eigen::Isometry3d pose(const json& p, const std::string& path) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = vec3(field(p, "position", path), path + ".position");
  const auto& q = field(p, "orientation", path);
  if (!q.is_array() || q.size() != 4) throw InputError(path + ".orientation: expected [w, x, y, z]");
  double c[4];
  for (size_t i = 0; i < 4; ++i) {
    if (!q[i].is_number()) throw InputError(path + ".orientation[" + std::to_string(i) + "]: expected a number");
    c[i] = q[i].get<double>();
  }
  const Eigen::Quaterniond quat(c[0], c[1], c[2], c[3]);
  if (!std::isfinite(quat.norm()) || std::abs(quat.norm() - 1.0) > 1e-6)
    throw InputError(path + ".orientation: not a unit quaternion (norm " + std::to_string(quat.norm()) + ")");
  t.linear() = quat.normalized().toRotationMatrix();
  return t;
}

contact::Polyhedron model(const json& m, const std::string& path, const std::string& base_dir) {
  if (!m.is_string()) throw InputError(path + ": expected the path of an OFF model file");
  std::string file = m.get<std::string>();
  if (!file.empty() && file[0] != '/') file = base_dir + "/" + file;
  try {
    return contact::Polyhedron::load(file);
  } catch (const contact::ModelError& e) {
    throw InputError(path + ": " + e.what());
  }
}

const char* type_name(contact::ContactType t) {
  switch (t) {
    case contact::ContactType::kVertexFace: return "vertex-face";
    case contact::ContactType::kFaceVertex: return "face-vertex";
    case contact::ContactType::kEdgeEdge: return "edge-edge";
  }
  return "?";
}

json vec_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

struct Models {
  std::optional<contact::Polyhedron> grasped;
  std::optional<contact::Polyhedron> environment;
};

Models load_models(const json& input, const std::string& path, const std::string& base_dir) {
  Models m;
  if (!input.contains("models")) return m;
  const auto& models = input["models"];
  m.grasped = model(field(models, "grasped", path + ".models"), path + ".models.grasped", base_dir);
  m.environment = model(field(models, "environment", path + ".models"), path + ".models.environment", base_dir);
  return m;
}

double tolerance(const json& input) {
  if (!input.contains("tolerance_m")) return 1e-4;
  const auto& t = input["tolerance_m"];
  if (!t.is_number() || t.get<double>() <= 0 || t.get<double>() > 0.01)
    throw InputError("$.tolerance_m: expected a number in (0, 0.01] metres");
  return t.get<double>();
}

int optional_index(const json& c, const char* key, const std::string& path) {
  if (!c.contains(key)) return -1;
  const auto& v = c[key];
  if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 1'000'000)
    throw InputError(path + "." + key + ": expected a non-negative integer");
  return static_cast<int>(v.get<long long>());
}

// One contact state: given as contact elements, or as poses of the models (detected).
struct State {
  contact::ContactRelation relation;
  contact::RelationAnalysis analysis;
  std::optional<Eigen::Isometry3d> world_T_grasped;
};

State read_state(const json& s, const std::string& path, const Models& models, double tol) {
  State st;
  if (s.contains("poses")) {
    if (!models.grasped || !models.environment) throw InputError(path + ".poses: needs \"models\" (at the top level)");
    const auto& poses = s["poses"];
    const auto world_T_grasped = pose(field(poses, "grasped", path + ".poses"), path + ".poses.grasped");
    const auto world_T_environment = pose(field(poses, "environment", path + ".poses"), path + ".poses.environment");
    st.relation =
        contact::detect_contacts(*models.grasped, world_T_grasped, *models.environment, world_T_environment, tol);
    st.world_T_grasped = world_T_grasped;
  } else {
    const auto& contacts = field(s, "contacts", path);
    if (!contacts.is_array()) throw InputError(path + ".contacts: expected an array");
    for (size_t i = 0; i < contacts.size(); ++i) {
      const std::string at = path + ".contacts[" + std::to_string(i) + "]";
      contact::DetectedContact c;
      c.element = element(contacts[i], at);
      // Optional: feature ids (contacts are the same across states when these match) and a
      // singular group (the elements of one singular contact, of which one must hold).
      c.grasped_feature = optional_index(contacts[i], "grasped_feature", at);
      c.environment_feature = optional_index(contacts[i], "environment_feature", at);
      c.singular_group = optional_index(contacts[i], "singular_group", at);
      st.relation.contacts.push_back(c);
    }
  }
  st.analysis = contact::analyze_relation(st.relation);
  return st;
}

json state_json(const State& st, bool with_contacts) {
  const auto& a = st.analysis;
  json out = analysis_json(a.dofs);
  out["singular"] = a.singular;
  if (a.singular) {
    out["restricted"] = {{"translation", a.restricted_translation}, {"motion", a.restricted_motion}};
    out["true_singular_maintaining"] = {{"translation", a.true_singular_maintaining_translation},
                                        {"motion", a.true_singular_maintaining_motion}};
  }
  if (!with_contacts) return out;
  json contacts = json::array();
  for (const auto& c : st.relation.contacts) {
    json e = {{"type", type_name(c.element.type)},
              {"point", vec_json(c.element.point)},
              {"normal", vec_json(c.element.normal)},
              {"grasped_feature", c.grasped_feature},
              {"environment_feature", c.environment_feature}};
    if (c.element.type == contact::ContactType::kEdgeEdge) {
      e["edge1"] = vec_json(c.element.edge_grasped);
      e["edge2"] = vec_json(c.element.edge_environment);
    }
    if (c.singular_group >= 0) e["singular_group"] = c.singular_group;
    contacts.push_back(e);
  }
  out["contacts"] = contacts;
  return out;
}

json changes_json(const std::vector<contact::DofChange>& changes) {
  json out = json::array();
  for (const auto& c : changes)
    out.push_back({{"from", contact::to_string(c.from)}, {"to", contact::to_string(c.to)}, {"count", c.count}});
  return out;
}

json analyze_states(const json& input, const std::string& base_dir) {
  const auto& states = input["states"];
  if (!states.is_array() || states.empty()) throw InputError("$.states: expected a non-empty array");
  const Models models = load_models(input, "$", base_dir);
  const double tol = tolerance(input);
  std::vector<State> read;
  json out_states = json::array();
  for (size_t i = 0; i < states.size(); ++i) {
    read.push_back(read_state(states[i], "$.states[" + std::to_string(i) + "]", models, tol));
    out_states.push_back(state_json(read.back(), false));
  }
  json transitions = json::array();
  for (size_t i = 0; i + 1 < read.size(); ++i) {
    std::optional<contact::DemonstratedMotion> motion;
    if (read[i].world_T_grasped && read[i + 1].world_T_grasped)
      motion = contact::DemonstratedMotion{*read[i].world_T_grasped, *read[i + 1].world_T_grasped};
    const auto plan = contact::plan_transition(read[i].relation, read[i].analysis, read[i + 1].relation,
                                               read[i + 1].analysis, motion);
    transitions.push_back({{"from", i},
                           {"to", i + 1},
                           {"possible", plan.possible},
                           {"sub_skill", contact::to_string(plan.sub_skill)},
                           {"translation_sub_skill", contact::to_string(plan.translation_skill)},
                           {"rotation_sub_skill", contact::to_string(plan.rotation_skill)},
                           {"translation_changes", changes_json(plan.translation_changes)},
                           {"rotation_changes", changes_json(plan.rotation_changes)},
                           {"direction", vec_json(plan.direction)},
                           {"rotation_axis", vec_json(plan.rotation_axis)},
                           {"axis_point", vec_json(plan.axis_point_m)}});
  }
  return {{"states", out_states}, {"transitions", transitions}};
}

}  // namespace

int analyze(const std::string& path, std::ostream& out, std::ostream& err) {
  std::ifstream in(path);
  if (!in) {
    err << "mitori analyze: " << path << ": cannot open\n";
    return 1;
  }
  json input;
  try {
    input = json::parse(in);
  } catch (const json::parse_error& e) {
    err << "mitori analyze: " << path << ": not valid JSON: " << e.what() << "\n";
    return 1;
  }
  try {
    if (!input.is_object()) throw InputError("$: expected an object with \"contacts\"");
    std::string base_dir = std::filesystem::path(path).parent_path().string();
    if (base_dir.empty()) base_dir = ".";
    json result;
    if (input.contains("states")) {
      result = analyze_states(input, base_dir);
    } else if (input.contains("contacts")) {
      result = state_json(read_state(input, "$", {}, 1e-4), false);
    } else if (input.contains("models") || input.contains("poses")) {
      const Models models = load_models(input, "$", base_dir);
      if (!input.contains("poses")) throw InputError("$.poses: missing");
      result = state_json(read_state(input, "$", models, tolerance(input)), true);
    } else {
      throw InputError("$: expected \"contacts\", \"states\" or \"models\" with \"poses\"");
    }
    out << result.dump(2) << "\n";
    return 0;
  } catch (const InputError& e) {
    err << "mitori analyze: " << path << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mitori::tools

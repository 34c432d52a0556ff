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
    throw InputError(path + ".type: unknown contact type '" + t +
                     "' (vertex-face, face-vertex, edge-edge)");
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

// {"models": {"grasped": FILE, "environment": FILE}, "poses": {"grasped": POSE, ...},
//  "tolerance_m": 1e-4}: detect the contacts first, then analyse them.
json analyze_models(const json& input, const std::string& base_dir) {
  const auto& models = field(input, "models", "$");
  const auto& poses = field(input, "poses", "$");
  const auto grasped = model(field(models, "grasped", "$.models"), "$.models.grasped", base_dir);
  const auto environment = model(field(models, "environment", "$.models"), "$.models.environment", base_dir);
  const auto world_T_grasped = pose(field(poses, "grasped", "$.poses"), "$.poses.grasped");
  const auto world_T_environment = pose(field(poses, "environment", "$.poses"), "$.poses.environment");
  double tolerance = 1e-4;
  if (input.contains("tolerance_m")) {
    const auto& t = input["tolerance_m"];
    if (!t.is_number() || t.get<double>() <= 0 || t.get<double>() > 0.01)
      throw InputError("$.tolerance_m: expected a number in (0, 0.01] metres");
    tolerance = t.get<double>();
  }
  const auto relation = contact::detect_contacts(grasped, world_T_grasped, environment, world_T_environment, tolerance);
  const auto a = contact::analyze_relation(relation);
  json out = analysis_json(a.dofs);
  out["singular"] = a.singular;
  if (a.singular) {
    out["restricted"] = {{"translation", a.restricted_translation}, {"motion", a.restricted_motion}};
    out["true_singular_maintaining"] = {{"translation", a.true_singular_maintaining_translation},
                                        {"motion", a.true_singular_maintaining_motion}};
  }
  json contacts = json::array();
  for (const auto& c : relation.contacts) {
    json e = {{"type", type_name(c.element.type)}, {"point", vec_json(c.element.point)},
              {"normal", vec_json(c.element.normal)}, {"grasped_feature", c.grasped_feature},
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

json analyze_relation(const json& relation, const std::string& path) {
  const auto& contacts = field(relation, "contacts", path);
  if (!contacts.is_array()) throw InputError(path + ".contacts: expected an array");
  std::vector<contact::ContactElement> elements;
  for (size_t i = 0; i < contacts.size(); ++i)
    elements.push_back(element(contacts[i], path + ".contacts[" + std::to_string(i) + "]"));
  return analysis_json(contact::analyze_motion(elements));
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
    if (input.contains("states"))
      throw InputError("$.states: not supported yet (one relation: {\"contacts\": [...]} or "
                       "{\"models\": ..., \"poses\": ...})");
    const std::string base_dir = std::filesystem::path(path).parent_path().string();
    const json result = input.contains("models") || input.contains("poses")
                            ? analyze_models(input, base_dir.empty() ? "." : base_dir)
                            : analyze_relation(input, "$");
    out << result.dump(2) << "\n";
    return 0;
  } catch (const InputError& e) {
    err << "mitori analyze: " << path << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mitori::tools

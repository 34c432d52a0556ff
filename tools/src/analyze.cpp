#include "analyze.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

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
    for (const char* later : {"states", "models", "poses"}) {
      if (input.contains(later))
        throw InputError(std::string("$.") + later +
                         ": not supported yet (this build analyses one relation: {\"contacts\": [...]})");
    }
    out << analyze_relation(input, "$").dump(2) << "\n";
    return 0;
  } catch (const InputError& e) {
    err << "mitori analyze: " << path << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mitori::tools

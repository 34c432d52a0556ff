#include "mitori/contact/polyhedron.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace mitori::contact {

namespace {

// Geometric tolerances relative to the model's size (its bounding-box diagonal).
constexpr double kPlanarity = 1e-9;
constexpr double kFlatEdge = 1e-9;

[[noreturn]] void fail(const std::string& source, const std::string& what) { throw ModelError(source + ": " + what); }

}  // namespace

Polyhedron Polyhedron::from_faces(std::string name, std::vector<Eigen::Vector3d> vertices,
                                  std::vector<std::vector<int>> faces) {
  Polyhedron p;
  p.name = std::move(name);
  const std::string& src = p.name;
  if (vertices.size() < 4) fail(src, "a solid needs at least 4 vertices");
  if (faces.size() < 4) fail(src, "a solid needs at least 4 faces");
  Eigen::Vector3d lo = vertices[0];
  Eigen::Vector3d hi = vertices[0];
  for (const auto& v : vertices) {
    if (!v.allFinite()) fail(src, "a vertex is not finite");
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double size = (hi - lo).norm();
  if (size <= 0) fail(src, "all vertices coincide");
  p.vertices = std::move(vertices);
  const int nv = static_cast<int>(p.vertices.size());

  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& idx = faces[f];
    const std::string where = "face " + std::to_string(f);
    if (idx.size() < 3) fail(src, where + ": fewer than 3 vertices");
    for (size_t i = 0; i < idx.size(); ++i) {
      if (idx[i] < 0 || idx[i] >= nv) fail(src, where + ": vertex index " + std::to_string(idx[i]) + " out of range");
      for (size_t j = 0; j < i; ++j)
        if (idx[i] == idx[j]) fail(src, where + ": vertex " + std::to_string(idx[i]) + " repeated");
    }
    // Newell's method: robust normal of a planar polygon, length = twice its area.
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < idx.size(); ++i) {
      const auto& a = p.vertices[static_cast<size_t>(idx[i])];
      const auto& b = p.vertices[static_cast<size_t>(idx[(i + 1) % idx.size()])];
      n += a.cross(b);
    }
    if (n.norm() < 1e-12 * size * size) fail(src, where + ": zero area");
    n.normalize();
    const double offset = n.dot(p.vertices[static_cast<size_t>(idx[0])]);
    for (int v : idx) {
      if (std::abs(n.dot(p.vertices[static_cast<size_t>(v)]) - offset) > kPlanarity * size)
        fail(src, where + ": not planar (vertex " + std::to_string(v) + ")");
    }
    for (size_t i = 0; i < idx.size(); ++i) {
      const auto& a = p.vertices[static_cast<size_t>(idx[i])];
      const auto& b = p.vertices[static_cast<size_t>(idx[(i + 1) % idx.size()])];
      const auto& c = p.vertices[static_cast<size_t>(idx[(i + 2) % idx.size()])];
      if ((b - a).cross(c - b).dot(n) < -kPlanarity * size * size)
        fail(src, where + ": not convex at vertex " + std::to_string(idx[(i + 1) % idx.size()]) +
                      " (split it into convex faces)");
    }
    p.faces.push_back({idx, n, offset});
  }

  // Closed and consistently oriented: every directed edge once, its reverse once.
  std::map<std::pair<int, int>, int> directed;
  for (size_t f = 0; f < p.faces.size(); ++f) {
    const auto& idx = p.faces[f].vertices;
    for (size_t i = 0; i < idx.size(); ++i) {
      const std::pair<int, int> e{idx[i], idx[(i + 1) % idx.size()]};
      if (!directed.emplace(e, static_cast<int>(f)).second)
        fail(src, "edge " + std::to_string(e.first) + "-" + std::to_string(e.second) + " runs the same way in faces " +
                      std::to_string(directed[e]) + " and " + std::to_string(f) +
                      " (inconsistent orientation or a non-manifold edge)");
    }
  }
  for (const auto& [e, f] : directed) {
    auto twin = directed.find({e.second, e.first});
    if (twin == directed.end())
      fail(src, "edge " + std::to_string(e.first) + "-" + std::to_string(e.second) + " of face " + std::to_string(f) +
                    " has no neighbouring face (the model is not closed)");
    if (e.first < e.second) {
      Edge edge{e.first, e.second, f, twin->second, EdgeKind::kConvex};
      const auto& nl = p.faces[static_cast<size_t>(f)].normal;
      const auto& nr = p.faces[static_cast<size_t>(twin->second)].normal;
      const Eigen::Vector3d dir = p.vertices[static_cast<size_t>(e.second)] - p.vertices[static_cast<size_t>(e.first)];
      // Convex when the right face turns away from the left one seen along the edge.
      const double turn = nl.cross(nr).dot(dir.normalized());
      if (std::abs(turn) < kFlatEdge && nl.dot(nr) > 0) {
        edge.kind = EdgeKind::kFlat;
      } else {
        edge.kind = turn > 0 ? EdgeKind::kConvex : EdgeKind::kConcave;
      }
      p.edges.push_back(edge);
    }
  }
  if (p.volume() <= 0) fail(src, "faces point inward (list them counter-clockwise seen from outside)");

  p.convex_vertex.assign(p.vertices.size(), true);
  p.vertex_faces.assign(p.vertices.size(), {});
  for (const auto& e : p.edges) {
    if (e.kind == EdgeKind::kConcave) {
      p.convex_vertex[static_cast<size_t>(e.a)] = false;
      p.convex_vertex[static_cast<size_t>(e.b)] = false;
    }
  }
  for (size_t f = 0; f < p.faces.size(); ++f)
    for (int v : p.faces[f].vertices) p.vertex_faces[static_cast<size_t>(v)].push_back(static_cast<int>(f));
  for (size_t v = 0; v < p.vertices.size(); ++v)
    if (p.vertex_faces[v].empty()) fail(src, "vertex " + std::to_string(v) + " belongs to no face");
  // Patches: union of faces across flat edges, labelled by their lowest face index.
  p.face_patch.resize(p.faces.size());
  for (size_t f = 0; f < p.faces.size(); ++f) p.face_patch[f] = static_cast<int>(f);
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& e : p.edges) {
      if (e.kind != EdgeKind::kFlat) continue;
      int& l = p.face_patch[static_cast<size_t>(e.face_left)];
      int& r = p.face_patch[static_cast<size_t>(e.face_right)];
      if (l != r) {
        l = r = std::min(l, r);
        changed = true;
      }
    }
  }
  return p;
}

double Polyhedron::volume() const {
  double six_v = 0;
  for (const auto& f : faces) {
    const auto& a = vertices[static_cast<size_t>(f.vertices[0])];
    for (size_t i = 1; i + 1 < f.vertices.size(); ++i) {
      const auto& b = vertices[static_cast<size_t>(f.vertices[i])];
      const auto& c = vertices[static_cast<size_t>(f.vertices[i + 1])];
      six_v += a.dot(b.cross(c));
    }
  }
  return six_v / 6.0;
}

Polyhedron Polyhedron::parse_off(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::vector<std::string> lines;  // non-empty lines without comments, with their numbers
  std::vector<int> numbers;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    lines.push_back(line);
    numbers.push_back(n);
  }
  auto where = [&](size_t i) { return source + ":" + std::to_string(i < numbers.size() ? numbers[i] : n); };
  if (lines.empty() || lines[0].find("OFF") == std::string::npos)
    throw ModelError(where(0) + ": expected the OFF header");
  if (lines.size() < 2) throw ModelError(where(1) + ": expected '<vertices> <faces> <edges>'");
  std::istringstream counts(lines[1]);
  long nv = -1;
  long nf = -1;
  if (!(counts >> nv >> nf) || nv < 4 || nf < 4)
    throw ModelError(where(1) + ": expected '<vertices> <faces> <edges>' with at least 4 of each");
  if (lines.size() < static_cast<size_t>(2 + nv + nf))
    throw ModelError(where(lines.size()) + ": file ends before " + std::to_string(nv) + " vertices and " +
                     std::to_string(nf) + " faces");
  std::vector<Eigen::Vector3d> vertices;
  for (long i = 0; i < nv; ++i) {
    const size_t li = static_cast<size_t>(2 + i);
    std::istringstream v(lines[li]);
    double x = 0, y = 0, z = 0;
    std::string rest;
    if (!(v >> x >> y >> z) || (v >> rest)) throw ModelError(where(li) + ": expected 'x y z'");
    vertices.emplace_back(x, y, z);
  }
  std::vector<std::vector<int>> faces;
  for (long i = 0; i < nf; ++i) {
    const size_t li = static_cast<size_t>(2 + nv + i);
    std::istringstream f(lines[li]);
    int k = 0;
    if (!(f >> k) || k < 3) throw ModelError(where(li) + ": expected 'k i1 ... ik' with k >= 3");
    std::vector<int> idx(static_cast<size_t>(k));
    for (auto& x : idx)
      if (!(f >> x)) throw ModelError(where(li) + ": expected " + std::to_string(k) + " vertex indices");
    faces.push_back(std::move(idx));
  }
  try {
    return from_faces(source, std::move(vertices), std::move(faces));
  } catch (const ModelError& e) {
    throw;  // from_faces already names the source
  }
}

Polyhedron Polyhedron::load(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ModelError(file.string() + ": cannot open model file");
  std::ostringstream os;
  os << in.rdbuf();
  return parse_off(os.str(), file.string());
}

}  // namespace mitori::contact

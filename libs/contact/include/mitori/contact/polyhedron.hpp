// Rigid polyhedral CAD models: vertices, convex faces with outward normals, edges classified
// convex / concave / flat, loaded from OFF files and validated (closed, consistently oriented,
// outward). Pure: Eigen only.
//
// File format: OFF (Geomview), in metres, faces listed counter-clockwise seen from outside:
//     OFF
//     # comments anywhere after '#'
//     <vertices> <faces> <edges, ignored>
//     x y z                       one line per vertex
//     k i1 ... ik                 one line per face: a convex planar polygon
// A face with a hole is split into convex pieces; edges between coplanar pieces are "flat"
// and take no part in contacts.
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace mitori::contact {

class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Face {
  std::vector<int> vertices;  // counter-clockwise seen from outside
  Eigen::Vector3d normal;     // outward unit normal
  double offset = 0;          // normal . x = offset on the face's plane
};

enum class EdgeKind { kConvex, kConcave, kFlat };

struct Edge {
  int a = 0;  // vertex indices; a -> b runs counter-clockwise in face_left
  int b = 0;
  int face_left = 0;
  int face_right = 0;
  EdgeKind kind = EdgeKind::kConvex;
};

struct Polyhedron {
  std::string name;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces;
  std::vector<Edge> edges;
  std::vector<bool> convex_vertex;             // no concave edge meets the vertex
  std::vector<std::vector<int>> vertex_faces;  // faces around each vertex
  // Coplanar faces joined by flat edges form one surface ("patch"); a contact's face feature
  // is its patch (the lowest face index in it), so a face split into convex pieces is still
  // one face to the contact analysis.
  std::vector<int> face_patch;

  // Parses OFF text; throws ModelError naming the source, line and what is wrong.
  static Polyhedron parse_off(const std::string& text, const std::string& source);
  static Polyhedron load(const std::filesystem::path& file);

  // Builds and validates from vertices and faces (counter-clockwise from outside).
  static Polyhedron from_faces(std::string name, std::vector<Eigen::Vector3d> vertices,
                               std::vector<std::vector<int>> faces);

  double volume() const;
};

}  // namespace mitori::contact

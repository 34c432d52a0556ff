#include "mitori/parts/maker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "convex_pieces.hpp"

namespace mitori::parts {

namespace {

using Loop = std::vector<int>;

std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g mm", m * 1000.0);
  return buf;
}

// Pieces of a 2D region as faces: point indices mapped to model vertices, and for a face seen
// from below (normal -z) the loop reversed, keeping its first point.
std::vector<Loop> faces_of(const std::vector<Loop>& pieces, const std::vector<int>& vertex_of, bool from_below) {
  std::vector<Loop> out;
  for (const auto& piece : pieces) {
    Loop f;
    for (int i : piece) f.push_back(vertex_of[static_cast<size_t>(i)]);
    if (from_below) std::reverse(f.begin() + 1, f.end());
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<int> range(int first, int count) {
  std::vector<int> v;
  for (int i = 0; i < count; ++i) v.push_back(first + i);
  return v;
}

// A ring of quads between two rings of n vertices: quad j = upper j, upper j+1, lower j+1,
// lower j. Counter-clockwise from outside for a peg's sides (the section counter-clockwise
// below the ring) and from inside the hole for a hole's walls.
void add_band(std::vector<Loop>& faces, int upper, int lower, int n) {
  for (int j = 0; j < n; ++j) faces.push_back({upper + j, upper + (j + 1) % n, lower + (j + 1) % n, lower + j});
}

void append(std::vector<Loop>& to, const std::vector<Loop>& from) { to.insert(to.end(), from.begin(), from.end()); }

// Why a split face never comes first: contact::symmetries tries the first face's vertex loop
// against every face's loop, so the first face must be one every symmetry maps onto a face
// with the same loop. An unsplit face is; the pieces of a split one need not be (an L's cap
// is split without regard to the L's mirror line).

}  // namespace

contact::Polyhedron prism_peg(const Section& section, double length_m, std::string name) {
  const std::string where = "prism_peg '" + name + "': ";
  try {
    check_section(section, "section");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + e.what());
  }
  if (!std::isfinite(length_m) || length_m <= 0)
    throw std::invalid_argument(where + "length_m = " + mm(length_m) + ": must be > 0");
  const int n = static_cast<int>(section.points.size());
  std::vector<Eigen::Vector3d> vertices;
  for (const double z : {0.0, length_m})
    for (const auto& p : section.points) vertices.emplace_back(p.x(), p.y(), z);
  const auto pieces = convex_pieces(section.points);
  std::vector<Loop> caps = faces_of(pieces, range(0, n), true);
  append(caps, faces_of(pieces, range(n, n), false));
  std::vector<Loop> sides;
  add_band(sides, 0, n, n);  // bottom ring as "upper": quad j = b_j, b_j+1, t_j+1, t_j
  std::vector<Loop> faces;
  if (pieces.size() == 1) {
    append(faces, caps);
    append(faces, sides);
  } else {
    append(faces, sides);
    append(faces, caps);
  }
  return contact::Polyhedron::from_faces(std::move(name), std::move(vertices), std::move(faces));
}

contact::Polyhedron holed_block(const BlockSpec& spec, std::string name) {
  const std::string where = "holed_block '" + name + "': ";
  auto fail = [&](const std::string& what) { throw std::invalid_argument(where + what); };
  const HoleSpec& hole = spec.hole;
  const double sx = spec.size_m.x(), sy = spec.size_m.y(), height = spec.size_m.z();
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(spec.size_m[i]) || spec.size_m[i] <= 0)
      fail(std::string("size_m.") + "xyz"[i] + " = " + mm(spec.size_m[i]) + ": must be > 0");
  try {
    check_section(hole.section, "hole.section");
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  if (!std::isfinite(hole.clearance_m) || hole.clearance_m < 0)
    fail("hole.clearance_m = " + mm(hole.clearance_m) + ": must be >= 0");
  if (!std::isfinite(hole.chamfer_m) || hole.chamfer_m < 0)
    fail("hole.chamfer_m = " + mm(hole.chamfer_m) + ": must be >= 0");
  if (!hole.centre_m.allFinite()) fail("hole.centre_m: not finite");
  if (!std::isfinite(hole.yaw_rad)) fail("hole.yaw_rad: not finite");
  const double depth = hole.through ? height : hole.depth_m;
  if (!hole.through) {
    if (!std::isfinite(depth) || depth <= 0) fail("hole.depth_m = " + mm(depth) + ": must be > 0");
    if (depth > height - kMinWall_m)
      fail("hole.depth_m = " + mm(depth) + ": a blind hole must leave a floor of at least " + mm(kMinWall_m) +
           " under it (block height " + mm(height) + "); set hole.through for a through hole");
  }
  if (hole.chamfer_m >= depth)
    fail("hole.chamfer_m = " + mm(hole.chamfer_m) + ": must be less than the hole's depth (" + mm(depth) + ")");

  Section wall_section, mouth_section;
  try {
    wall_section = offset(hole.section, hole.clearance_m);
  } catch (const std::invalid_argument& e) {
    fail("hole.clearance_m = " + mm(hole.clearance_m) + ": " + e.what());
  }
  try {
    mouth_section = offset(hole.section, hole.clearance_m + hole.chamfer_m);
  } catch (const std::invalid_argument& e) {
    fail("hole.chamfer_m = " + mm(hole.chamfer_m) + ": " + e.what());
  }
  const auto wall = placed(wall_section, hole.yaw_rad, hole.centre_m);
  const auto mouth = placed(mouth_section, hole.yaw_rad, hole.centre_m);
  for (const auto& p : mouth) {
    const double margin = std::min(sx / 2 - std::abs(p.x()), sy / 2 - std::abs(p.y()));
    if (margin < kMinWall_m - 1e-12) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "hole.centre_m = (%g, %g) mm, hole.yaw_rad = %g: ", hole.centre_m.x() * 1000,
                    hole.centre_m.y() * 1000, hole.yaw_rad);
      char at[160];
      std::snprintf(at, sizeof at, "the hole's outline at the top face reaches (%g, %g) mm, %g mm from the edge",
                    p.x() * 1000, p.y() * 1000, margin * 1000);
      fail(std::string(buf) + at + " of the " + mm(sx) + " x " + mm(sy) + " top face (a wall of at least " +
           mm(kMinWall_m) + " is needed)");
    }
  }

  const int n = static_cast<int>(wall.size());
  const bool chamfered = hole.chamfer_m > 0;
  std::vector<Eigen::Vector3d> vertices;
  const std::vector<Eigen::Vector2d> box{{-sx / 2, -sy / 2}, {sx / 2, -sy / 2}, {sx / 2, sy / 2}, {-sx / 2, sy / 2}};
  for (const double z : {0.0, height})
    for (const auto& p : box) vertices.emplace_back(p.x(), p.y(), z);
  const int mouth_ring = 8;
  for (const auto& p : mouth) vertices.emplace_back(p.x(), p.y(), height);
  const int wall_top = chamfered ? mouth_ring + n : mouth_ring;
  if (chamfered)
    for (const auto& p : wall) vertices.emplace_back(p.x(), p.y(), height - hole.chamfer_m);
  const int bottom_ring = wall_top + n;
  for (const auto& p : wall) vertices.emplace_back(p.x(), p.y(), height - depth);

  auto joined = [](std::vector<int> a, const std::vector<int>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  std::vector<Loop> bottom;
  if (hole.through)
    bottom = faces_of(convex_pieces(box, wall), joined(range(0, 4), range(bottom_ring, n)), true);
  else
    bottom = {{0, 3, 2, 1}};
  const std::vector<Loop> sides{{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::vector<Loop> faces;
  if (hole.through) {
    append(faces, sides);
    append(faces, bottom);
  } else {
    append(faces, bottom);
    append(faces, sides);
  }
  append(faces, faces_of(convex_pieces(box, mouth), joined(range(4, 4), range(mouth_ring, n)), false));
  if (chamfered) add_band(faces, mouth_ring, wall_top, n);
  add_band(faces, wall_top, bottom_ring, n);
  if (!hole.through) append(faces, faces_of(convex_pieces(wall), range(bottom_ring, n), false));
  return contact::Polyhedron::from_faces(std::move(name), std::move(vertices), std::move(faces));
}

}  // namespace mitori::parts

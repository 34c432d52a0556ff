// Prism part pairs for the world's tests, built as the catalogue builds them: a prism peg (its
// section's centroid at the origin, extruded z = 0..length) and a box block (origin at its
// bottom face's centre) with one prism hole, the peg's section offset outward by a clearance,
// anywhere on the top face and turned about z, blind or through. Faces are convex pieces.
// Written to a folder as peg.off and block.off, so that they load as a shipped pair does.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/world/geometry.hpp"

namespace mitori::testing {

using Section = std::vector<Eigen::Vector2d>;

// A regular n-gon, counter-clockwise, of circumradius r, a vertex at angle `phase_rad`.
inline Section regular_polygon(int n, double r, double phase_rad = 0) {
  Section s;
  for (int i = 0; i < n; ++i) {
    const double a = phase_rad + 2 * std::numbers::pi * i / n;
    s.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return s;
}

inline Section rectangle(double x_m, double y_m) {
  return {{-x_m / 2, -y_m / 2}, {x_m / 2, -y_m / 2}, {x_m / 2, y_m / 2}, {-x_m / 2, y_m / 2}};
}

struct PrismPair {
  Section peg_section;
  double peg_length_m = 0.08;
  Eigen::Vector3d block_size_m{0.1, 0.1, 0.06};
  double clearance_m = 1e-4;
  Eigen::Vector2d hole_centre_m = Eigen::Vector2d::Zero();
  double hole_yaw_rad = 0;
  double hole_depth_m = 0.04;
  bool through = false;
  double chamfer_m = 0;  // a 45-degree chamfer at the mouth (0: none)
};

class ModelBuilder {
 public:
  int vertex(const Eigen::Vector3d& p) {
    for (size_t i = 0; i < vertices_.size(); ++i)
      if ((vertices_[i] - p).norm() < 1e-12) return static_cast<int>(i);
    vertices_.push_back(p);
    return static_cast<int>(vertices_.size() - 1);
  }
  // A planar convex face through `points`, ordered counter-clockwise seen from where `outward` points.
  void face(std::vector<Eigen::Vector3d> points, const Eigen::Vector3d& outward) {
    Eigen::Vector3d newell = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < points.size(); ++i) newell += points[i].cross(points[(i + 1) % points.size()]);
    if (newell.dot(outward) < 0) std::reverse(points.begin(), points.end());
    std::vector<int> f;
    for (const auto& p : points) f.push_back(vertex(p));
    faces_.push_back(f);
  }
  contact::Polyhedron build(const std::string& name) {
    return contact::Polyhedron::from_faces(name, vertices_, faces_);
  }

 private:
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<std::vector<int>> faces_;
};

inline Eigen::Vector3d at(const Eigen::Vector2d& p, double z) { return {p.x(), p.y(), z}; }

inline contact::Polyhedron prism_peg(const Section& section, double length_m) {
  ModelBuilder b;
  std::vector<Eigen::Vector3d> bottom, top;
  for (const auto& p : section) {
    bottom.push_back(at(p, 0));
    top.push_back(at(p, length_m));
  }
  b.face(bottom, -Eigen::Vector3d::UnitZ());
  b.face(top, Eigen::Vector3d::UnitZ());
  for (size_t i = 0; i < section.size(); ++i) {
    const auto& a = section[i];
    const auto& c = section[(i + 1) % section.size()];
    const Eigen::Vector2d n(c.y() - a.y(), a.x() - c.x());
    b.face({at(a, 0), at(c, 0), at(c, length_m), at(a, length_m)}, at(n, 0));
  }
  return b.build("test peg");
}

// Where the ray from the hole's centre through `through` leaves the block's outline (+-half).
inline Eigen::Vector2d outline_point(const Eigen::Vector2d& centre, const Eigen::Vector2d& half,
                                     const Eigen::Vector2d& through) {
  const Eigen::Vector2d d = through - centre;
  double t = INFINITY;
  for (int k = 0; k < 2; ++k)
    if (d(k) != 0) t = std::min(t, ((d(k) > 0 ? half(k) : -half(k)) - centre(k)) / d(k));
  return centre + t * d;
}

// The face between the block's outline and a convex hole outline at height z, as convex pieces:
// each hole edge with the outline between the rays from the hole's centre through its ends.
inline void annulus(ModelBuilder& b, const Section& hole, const Eigen::Vector2d& centre, const Eigen::Vector2d& half,
                    double z, const Eigen::Vector3d& outward) {
  const auto ray = [&](const Eigen::Vector2d& through) { return outline_point(centre, half, through); };
  const Section corners{{half.x(), half.y()}, {-half.x(), half.y()}, {-half.x(), -half.y()}, {half.x(), -half.y()}};
  const auto angle = [&](const Eigen::Vector2d& p) { return std::atan2(p.y() - centre.y(), p.x() - centre.x()); };
  for (size_t i = 0; i < hole.size(); ++i) {
    const auto& h0 = hole[i];
    const auto& h1 = hole[(i + 1) % hole.size()];
    const Eigen::Vector2d o0 = ray(h0), o1 = ray(h1);
    std::vector<Eigen::Vector3d> piece{at(h1, z), at(h0, z), at(o0, z)};
    const double a0 = angle(o0);
    double span = angle(o1) - a0;
    while (span <= 0) span += 2 * std::numbers::pi;
    std::vector<std::pair<double, Eigen::Vector2d>> between;
    for (const auto& c : corners) {
      double a = angle(c) - a0;
      while (a < 0) a += 2 * std::numbers::pi;
      if (a > 1e-9 && a < span - 1e-9) between.emplace_back(a, c);
    }
    std::sort(between.begin(), between.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
    for (const auto& [a, c] : between) piece.push_back(at(c, z));
    piece.push_back(at(o1, z));
    b.face(piece, outward);
  }
}

// The block with its hole (the hole's section convex), chamfered at the mouth when asked.
inline contact::Polyhedron holed_block(const PrismPair& pair) {
  ModelBuilder b;
  const Eigen::Vector2d half = pair.block_size_m.head<2>() / 2;
  const double top = pair.block_size_m.z();
  const double bottom = pair.through ? 0.0 : top - pair.hole_depth_m;
  const Eigen::Rotation2Dd turn(pair.hole_yaw_rad);
  Section hole, mouth;
  for (const auto& p : parts::offset_polygon(pair.peg_section, pair.clearance_m))
    hole.push_back(pair.hole_centre_m + turn * p);
  for (const auto& p : parts::offset_polygon(pair.peg_section, pair.clearance_m + pair.chamfer_m))
    mouth.push_back(pair.hole_centre_m + turn * p);
  const double walls_top = top - pair.chamfer_m;
  const Section outline{{-half.x(), -half.y()}, {half.x(), -half.y()}, {half.x(), half.y()}, {-half.x(), half.y()}};
  // The outer sides, with the points where the top face's (and a through hole's bottom face's)
  // pieces meet their edges, so that every edge has its neighbour.
  for (size_t i = 0; i < 4; ++i) {
    const auto& a = outline[i];
    const auto& c = outline[(i + 1) % 4];
    const Eigen::Vector2d n(c.y() - a.y(), a.x() - c.x());
    const auto cuts = [&](const Section& outline_of) {  // along a -> c
      std::vector<double> out;
      for (const auto& h : outline_of) {
        const Eigen::Vector2d o = outline_point(pair.hole_centre_m, half, h);
        const double s = (o - a).dot(c - a) / (c - a).squaredNorm();
        if (std::abs(n.normalized().dot(o - a)) < 1e-12 && s > 1e-9 && s < 1 - 1e-9) out.push_back(s);
      }
      std::sort(out.begin(), out.end());
      return out;
    };
    std::vector<Eigen::Vector3d> side{at(a, 0)};
    if (pair.through)
      for (const double s : cuts(hole)) side.push_back(at(a + s * (c - a), 0));
    side.push_back(at(c, 0));
    side.push_back(at(c, top));
    const auto top_cuts = cuts(mouth);
    for (auto s = top_cuts.rbegin(); s != top_cuts.rend(); ++s) side.push_back(at(a + *s * (c - a), top));
    side.push_back(at(a, top));
    b.face(side, at(n, 0));
  }
  annulus(b, mouth, pair.hole_centre_m, half, top, Eigen::Vector3d::UnitZ());
  if (pair.through) {
    annulus(b, hole, pair.hole_centre_m, half, 0, -Eigen::Vector3d::UnitZ());
  } else {
    b.face({at(outline[0], 0), at(outline[1], 0), at(outline[2], 0), at(outline[3], 0)}, -Eigen::Vector3d::UnitZ());
    std::vector<Eigen::Vector3d> floor;
    for (const auto& p : hole) floor.push_back(at(p, bottom));
    b.face(floor, Eigen::Vector3d::UnitZ());
  }
  for (size_t i = 0; i < hole.size(); ++i) {
    const auto& a = hole[i];
    const auto& c = hole[(i + 1) % hole.size()];
    const Eigen::Vector2d into(a.y() - c.y(), c.x() - a.x());  // to the left of a -> c: the hole's inside
    b.face({at(a, bottom), at(c, bottom), at(c, walls_top), at(a, walls_top)}, at(into, 0));
    if (pair.chamfer_m > 0)
      b.face({at(a, walls_top), at(c, walls_top), at(mouth[(i + 1) % hole.size()], top), at(mouth[i], top)},
             at(into, 0) + Eigen::Vector3d(0, 0, into.norm()));
  }
  return b.build("test block");
}

inline void write_off(const contact::Polyhedron& model, const std::filesystem::path& file) {
  std::ofstream out(file);
  out.precision(17);
  out << "OFF\n" << model.vertices.size() << " " << model.faces.size() << " 0\n";
  for (const auto& v : model.vertices) out << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& f : model.faces) {
    out << f.vertices.size();
    for (const int i : f.vertices) out << " " << i;
    out << "\n";
  }
}

// Writes the pair to <dir>/peg.off and block.off and loads it as a part pair.
inline world::PegInHoleModels write_pair(const PrismPair& pair, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  write_off(prism_peg(pair.peg_section, pair.peg_length_m), dir / "peg.off");
  write_off(holed_block(pair), dir / "block.off");
  return world::PegInHoleModels::load(dir);
}

}  // namespace mitori::testing

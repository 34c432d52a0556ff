// Small plane-geometry helpers the section checks and the face splitting share (internal).
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mitori::parts {

// Shorter edges count as zero length: a micrometre is far below any machined feature and far
// above the rounding of coordinates in metres.
inline constexpr double kMinEdge_m = 1e-6;
// |sin| of the turn below which three points count as on one line.
inline constexpr double kCollinear = 1e-9;

inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

inline double signed_area(const std::vector<Eigen::Vector2d>& p) {
  double a2 = 0;
  for (size_t i = 0; i < p.size(); ++i) a2 += cross(p[i], p[(i + 1) % p.size()]);
  return a2 / 2;
}

// The area centroid of a simple polygon.
inline Eigen::Vector2d area_centroid(const std::vector<Eigen::Vector2d>& p) {
  double a2 = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    const double w = cross(u, v);
    a2 += w;
    c += w * (u + v);
  }
  return c / (3.0 * a2);
}

// The outward unit normal of edge i (point i to i + 1) of a counter-clockwise polygon, exactly
// an axis where the edge runs along one.
inline Eigen::Vector2d outward_normal(const std::vector<Eigen::Vector2d>& p, size_t i) {
  const Eigen::Vector2d d = p[(i + 1) % p.size()] - p[i];
  if (d.y() == 0) return {0.0, d.x() > 0 ? -1.0 : 1.0};
  if (d.x() == 0) return {d.y() > 0 ? 1.0 : -1.0, 0.0};
  const Eigen::Vector2d u = d.normalized();
  return {u.y(), -u.x()};
}

// Every edge moved outward by d along its normal, each point to where its two edges' moved
// lines meet (sharp, mitred corners). Unchecked: offset() in section.cpp checks the result.
inline std::vector<Eigen::Vector2d> mitred_offset(const std::vector<Eigen::Vector2d>& p, double d) {
  const size_t n = p.size();
  std::vector<Eigen::Vector2d> out(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d before = outward_normal(p, (i + n - 1) % n), after = outward_normal(p, i);
    out[i] = p[i] + d * (before + after) / (1.0 + before.dot(after));
  }
  return out;
}

// Turning left by more than the collinear tolerance at a -> b -> c.
inline bool turns_left(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d e1 = b - a, e2 = c - b;
  return cross(e1, e2) > kCollinear * e1.norm() * e2.norm();
}

// Every corner turns left: a convex polygon, counter-clockwise, no straight corner.
inline bool strictly_convex(const std::vector<Eigen::Vector2d>& p) {
  const size_t n = p.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i)
    if (!turns_left(p[i], p[(i + 1) % n], p[(i + 2) % n])) return false;
  return signed_area(p) > 0;
}

// Whether closed segments ab and cd share a point (touching counts).
inline bool segments_meet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                          const Eigen::Vector2d& d) {
  const double scale = std::max({(b - a).norm(), (d - c).norm(), 1e-12});
  const double eps = 1e-12 * scale * scale;
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps)))
    return true;
  auto on = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& x, double side) {
    return std::abs(side) <= eps && (x - p).dot(x - q) <= eps;
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

}  // namespace mitori::parts

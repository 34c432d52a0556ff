#include "mitori/parts/section.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "geometry2d.hpp"

namespace mitori::parts {

namespace {

std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", m * 1000.0);
  return buf;
}

void require_positive(double v, const char* field) {
  if (!std::isfinite(v) || v <= 0) throw std::invalid_argument(std::string(field) + " = " + mm(v) + " mm: must be > 0");
}

}  // namespace

void check_section(const Section& section, const std::string& field) {
  const auto& p = section.points;
  const size_t n = p.size();
  auto fail = [&](const std::string& what) { throw std::invalid_argument(field + ": " + what); };
  if (n < 3) fail(std::to_string(n) + " points; a section needs at least 3");
  for (size_t i = 0; i < n; ++i)
    if (!p[i].allFinite()) fail("point " + std::to_string(i) + " is not finite");
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e = p[(i + 1) % n] - p[i];
    if (e.norm() < kMinEdge_m)
      fail("edge " + std::to_string(i) + "-" + std::to_string((i + 1) % n) + " has zero length (" + mm(e.norm()) +
           " mm)");
  }
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e1 = p[(i + 1) % n] - p[i];
    const Eigen::Vector2d e2 = p[(i + 2) % n] - p[(i + 1) % n];
    if (std::abs(cross(e1, e2)) <= kCollinear * e1.norm() * e2.norm())
      fail("points " + std::to_string(i) + ", " + std::to_string((i + 1) % n) + ", " + std::to_string((i + 2) % n) +
           " lie on a line (drop the middle one)");
  }
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_meet(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]))
        fail("edges " + std::to_string(i) + "-" + std::to_string((i + 1) % n) + " and " + std::to_string(j) + "-" +
             std::to_string((j + 1) % n) + " cross (the polygon self-intersects)");
    }
  if (signed_area(p) <= 0) fail("clockwise; list the points counter-clockwise");
}

Section rectangle(double width_x_m, double width_y_m) {
  require_positive(width_x_m, "rectangle width_x");
  require_positive(width_y_m, "rectangle width_y");
  const double x = width_x_m / 2, y = width_y_m / 2;
  return {{{-x, -y}, {x, -y}, {x, y}, {-x, y}}, "rectangle " + mm(width_x_m) + " x " + mm(width_y_m) + " mm"};
}

Section regular_polygon(int sides, double across_flats_m) {
  if (sides < 3) throw std::invalid_argument("regular_polygon sides = " + std::to_string(sides) + ": must be >= 3");
  require_positive(across_flats_m, "regular_polygon across_flats");
  const double pi = std::numbers::pi;
  const double radius = across_flats_m / 2 / std::cos(pi / sides);
  Section s;
  for (int k = 0; k < sides; ++k) {
    // Point 0 at the left end of the flat facing -y, then counter-clockwise.
    const double a = -pi / 2 - pi / sides + 2 * pi * k / sides;
    s.points.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  const char* names[] = {"", "", "", "triangle", "square", "pentagon", "hexagon", "heptagon", "octagon"};
  s.label = "regular " + (sides <= 8 ? std::string(names[sides]) : std::to_string(sides) + "-gon") + " " +
            mm(across_flats_m) + " mm across flats";
  if (sides == 3) s.label += " (side " + mm(across_flats_m * std::sqrt(3.0)) + " mm)";
  return s;
}

Section l_section(double width_x_m, double width_y_m, double thickness_m) {
  require_positive(width_x_m, "l_section width_x");
  require_positive(width_y_m, "l_section width_y");
  require_positive(thickness_m, "l_section thickness");
  if (thickness_m >= std::min(width_x_m, width_y_m))
    throw std::invalid_argument("l_section thickness = " + mm(thickness_m) + " mm: must be less than both widths (" +
                                mm(width_x_m) + ", " + mm(width_y_m) + " mm)");
  const double wx = width_x_m, wy = width_y_m, t = thickness_m;
  Section s{{{0, 0}, {wx, 0}, {wx, t}, {t, t}, {t, wy}, {0, wy}},
            "L " + mm(wx) + " x " + mm(wy) + " mm, legs " + mm(t) + " mm thick"};
  const Eigen::Vector2d c = centroid(s);
  for (auto& q : s.points) q -= c;
  return s;
}

Section offset(const Section& section, double d_m) {
  check_section(section);
  if (!std::isfinite(d_m)) throw std::invalid_argument("offset: distance is not finite");
  const auto& p = section.points;
  const size_t n = p.size();
  Section out{mitred_offset(p, d_m), section.label};
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d before = p[(i + 1) % n] - p[i];
    const Eigen::Vector2d after = out.points[(i + 1) % n] - out.points[i];
    if (after.dot(before) <= 0 || after.norm() < kMinEdge_m)
      throw std::invalid_argument("offset by " + mm(d_m) + " mm: edge " + std::to_string(i) + " (" + mm(before.norm()) +
                                  " mm long) vanishes");
  }
  try {
    check_section(out, "offset");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("offset by " + mm(d_m) + " mm: " + e.what());
  }
  return out;
}

double area(const Section& section) { return signed_area(section.points); }

Eigen::Vector2d centroid(const Section& section) { return area_centroid(section.points); }

double perimeter(const Section& section) {
  double l = 0;
  for (size_t i = 0; i < section.points.size(); ++i)
    l += (section.points[(i + 1) % section.points.size()] - section.points[i]).norm();
  return l;
}

bool is_convex(const Section& section) { return strictly_convex(section.points); }

Eigen::Vector2d extent(const Section& section) {
  Eigen::Vector2d lo = section.points.front(), hi = lo;
  for (const auto& q : section.points) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return hi - lo;
}

std::vector<Eigen::Vector2d> placed(const Section& section, double yaw_rad, const Eigen::Vector2d& centre_m) {
  const Eigen::Rotation2Dd turn(yaw_rad);
  std::vector<Eigen::Vector2d> out;
  for (const auto& q : section.points) out.push_back(turn * q + centre_m);
  return out;
}

}  // namespace mitori::parts

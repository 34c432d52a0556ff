// Cross-sections of prismatic parts: simple polygons in the xy plane, counter-clockwise, convex
// or not, in metres. A peg is its section extruded along z, and a hole is the section grown by
// the clearance; so the section's origin becomes the peg's axis. Pure: Eigen only.
//
// The makers centre every section so that its AREA CENTROID is at the origin: the axis a
// demonstrator's grasp and the recognised poses refer to is then the part's own, whatever its
// shape (for an L that is not the corner of its outline).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace mitori::parts {

struct Section {
  std::vector<Eigen::Vector2d> points;  // counter-clockwise, a simple polygon, no repeated point
  std::string label;                    // what it is, for comments in model files ("rectangle 36 x 22 mm")
};

// Throws std::invalid_argument naming `field` when `section` is not a simple counter-clockwise
// polygon: fewer than 3 points, a point not finite, a zero-length edge, three consecutive
// points on a line (the mitre of an offset is undefined there), edges that cross or touch, or
// clockwise order.
void check_section(const Section& section, const std::string& field = "section");

// width_x by width_y, the edges parallel to the axes; points from the (-x, -y) corner.
Section rectangle(double width_x_m, double width_y_m);
// A regular polygon with one flat facing -y: its first edge (points 0 -> 1) lies at
// y = -across_flats / 2. `across_flats_m` is twice the inscribed radius (for an odd number of
// sides, where a flat faces a corner, that is the diameter of the inscribed circle).
Section regular_polygon(int sides, double across_flats_m);
// An L: legs along +x (width_x long) and +y (width_y long), both `thickness_m` thick, the outer
// corner towards (-x, -y). Points from the outer corner, counter-clockwise.
Section l_section(double width_x_m, double width_y_m, double thickness_m);

// Every edge moved outward (to its right, walking counter-clockwise) by `d_m` (inward for a
// negative d), adjacent edge lines intersected (a mitre, so a rectangle stays a rectangle).
// Valid for non-convex sections while d is small against the edges; throws
// std::invalid_argument if an edge vanishes or turns round, or the result self-intersects.
Section offset(const Section& section, double d_m);

double area(const Section& section);               // m^2, positive (counter-clockwise)
Eigen::Vector2d centroid(const Section& section);  // of the area
double perimeter(const Section& section);
bool is_convex(const Section& section);
Eigen::Vector2d extent(const Section& section);  // width of the axis-aligned bounding box, x and y
// The section's points turned by yaw about the origin, then moved by `centre_m`.
std::vector<Eigen::Vector2d> placed(const Section& section, double yaw_rad, const Eigen::Vector2d& centre_m);

}  // namespace mitori::parts

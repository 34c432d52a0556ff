// The geometry of a peg-in-hole part pair, read from the CAD models
// themselves (models/<pair>/peg.off, block.off) rather than repeated as numbers: a prism peg
// (any polygonal section, convex or not) and a box-shaped block with one prism hole whose
// section is the peg's offset outward by the fit's clearance, blind or through, possibly with a
// 45-degree chamfer at its mouth, anywhere on the top face and turned about z.
// What the world simulates and task recognition needs to know of a pair (its fit's clearance).
// Pure: Eigen and libs/contact.
//
// Frames (those of the models): the peg's origin is its section's area centroid on its bottom
// face, +z along its axis; the block's origin is the centre of its bottom face, +z up, the hole
// opening in its top face. A peg pose in the block frame is block_T_peg. The hole's frame
// (block_T_hole) is the pose in which the peg sits centred in the hole with its bottom at the
// MOUTH: its origin on the hole's axis at the top face's level, +z up, turned about z so that the
// peg's section matches the hole's. The peg at the hole's bottom is block_T_hole * (0, 0,
// -hole_depth_m()).
#pragma once

#include <Eigen/Geometry>

#include <filesystem>
#include <vector>

#include "mitori/contact/polyhedron.hpp"

namespace mitori::parts {

using Polygon2d = std::vector<Eigen::Vector2d>;  // counter-clockwise, no repeated or collinear vertices

// The outward unit normal of edge i (vertex i to i + 1), exactly an axis for an edge along one.
Eigen::Vector2d edge_normal(const Polygon2d& polygon, size_t i);
// The polygon's signed area (> 0 counter-clockwise) and area centroid.
double polygon_area(const Polygon2d& polygon);
Eigen::Vector2d polygon_centroid(const Polygon2d& polygon);
// Whether `p` lies inside (by the parity of crossings; a point on the boundary may go either way).
bool inside_polygon(const Polygon2d& polygon, const Eigen::Vector2d& p);
// The distance from `p` to the polygon's boundary.
double boundary_distance(const Polygon2d& polygon, const Eigen::Vector2d& p);
// The polygon offset outward by `distance_m` with sharp (mitred) corners: every edge moved out
// along its normal, each vertex to where its two edges' moved lines meet.
Polygon2d offset_polygon(const Polygon2d& polygon, double distance_m);

struct PairGeometry {
  // ---- the peg (a prism: `peg_section_m` extruded from z = 0 to peg_length_m), peg frame ----
  Polygon2d peg_section_m;  // its area centroid at the origin
  double peg_length_m = 0;
  // ---- the block (a box), block frame ----
  Eigen::Vector3d block_min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d block_max_m = Eigen::Vector3d::Zero();
  // ---- the hole ----
  Eigen::Isometry3d block_T_hole = Eigen::Isometry3d::Identity();  // at the mouth (above)
  double hole_yaw_rad = 0;  // block_T_hole's turn about z: the smallest that matches the sections
  // The walls' section, hole frame: vertex i is the peg's vertex i offset outward by the clearance.
  Polygon2d hole_section_m;
  // The smallest distance from the centred peg to the walls (0: a zero-clearance fit, as the
  // shipped square pair; the contact physics then adds ContactMaterial::clearance_m).
  double clearance_m = 0;
  // The fit's play: the largest gap to a wall while the peg stands anywhere the walls let it
  // (2 clearances across a square hole, 3 from a triangular hole's corner to the wall
  // opposite). Where in it the peg floats is no part of the task's contact state.
  double play_m = 0;
  bool hole_through = false;   // a through hole: its "bottom" is the block's, on the table
  double hole_bottom_z_m = 0;  // block frame; block_min_m.z() for a through hole
  // A 45-degree chamfer at the mouth (0: none): at the top face the outline is hole_section_m
  // offset by chamfer_m, sloping down to the walls chamfer_m below the top face.
  double chamfer_m = 0;

  // ---- box summaries, for what draws or scores the hole as a box ----
  double peg_half_x_m = 0;  // half the peg section's extent along the peg's x and y
  double peg_half_y_m = 0;
  Eigen::Vector2d hole_centre_m = Eigen::Vector2d::Zero();  // x, y of the hole's axis, block frame
  double hole_half_x_m = 0;  // half the wall section's extent along the hole frame's x and y
  double hole_half_y_m = 0;

  double top_z_m() const { return block_max_m.z(); }
  double hole_depth_m() const { return top_z_m() - hole_bottom_z_m; }
  // The height (block frame) below which the walls are plain, above which the chamfer widens them.
  double wall_top_z_m() const { return top_z_m() - chamfer_m; }
  // The hole's outline at the top face (the walls' with the chamfer), hole frame.
  Polygon2d mouth_section_m() const;

  // Reads the pair from the models and checks them: the peg a prism (every vertex at z = 0 or
  // z = length, both caps the same polygon, its section's centroid at the origin); the block a
  // box with one prism hole opening upwards inside its top face (its walls vertical, its bottom
  // level or the block's, a chamfer at 45 degrees, the volumes matching); the hole's section the
  // peg's offset outward by a clearance >= 0, and the peg longer than the hole is deep. Throws
  // contact::ModelError naming the model and what does not fit.
  static PairGeometry from_models(const contact::Polyhedron& peg, const contact::Polyhedron& block);

  // Whether a point (block frame) lies in the hole's open space (its walls' prism from its
  // bottom up, the chamfer's widening near the mouth, unbounded above the top face).
  bool in_hole(const Eigen::Vector3d& p_block) const;
  // For a point (block frame) inside the block's material, the distance to the nearest point
  // of its surface (the outer box or the hole's, the chamfer's slope to rounding at its
  // corners); 0 outside.
  double block_depth_m(const Eigen::Vector3d& p_block) const;
  // For a point (peg frame) inside the peg, the distance to its surface; 0 outside.
  double peg_depth_m(const Eigen::Vector3d& p_peg) const;
};

// The fit's play (PairGeometry::play_m) when the two models are a pair PairGeometry reads (a
// prism peg, a box with its hole); 0 for any other two models, which are then taken as they are.
// Contact states are detected this much more loosely (a peg in a loose hole is held by its walls
// all the same).
double fit_play_m(const contact::Polyhedron& peg, const contact::Polyhedron& block);

}  // namespace mitori::parts

// The geometry of the thesis's peg-in-hole (chapter 6) as the world needs it, read from the CAD
// models themselves (models/peg.off, models/block.off) rather than repeated as numbers:
// the peg's cross-section and length, the block's outline, its top face and the blind hole.
// Pure: Eigen and libs/contact.
//
// Frames (those of the models): the peg's origin is the centre of its bottom face, +z along
// its axis; the block's origin is the centre of its bottom face, +z up, the hole opening in its
// top face. A peg pose in the block frame is block_T_peg.
#pragma once

#include <Eigen/Geometry>

#include <filesystem>
#include <vector>

#include "mitori/contact/polyhedron.hpp"

namespace mitori::world {

// An axis-aligned box of the block frame.
struct AlignedBox {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Zero();
};

struct PegInHoleGeometry {
  // The peg (a rectangular prism), in its own frame.
  double peg_half_x_m = 0;
  double peg_half_y_m = 0;
  double peg_length_m = 0;
  // The block (a rectangular box with a blind rectangular hole in its top face), block frame.
  Eigen::Vector3d block_min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d block_max_m = Eigen::Vector3d::Zero();
  Eigen::Vector2d hole_centre_m = Eigen::Vector2d::Zero();  // x, y of the hole's axis
  double hole_half_x_m = 0;
  double hole_half_y_m = 0;
  double hole_bottom_z_m = 0;

  double top_z_m() const { return block_max_m.z(); }
  double hole_depth_m() const { return top_z_m() - hole_bottom_z_m; }

  // Reads the dimensions from the models and checks they are a peg-in-hole of this shape:
  // the peg a box with its origin at the centre of its bottom face, the block a box with one
  // blind box-shaped hole opening upwards inside its top face, the peg no wider than the hole
  // (a zero-clearance fit is allowed) and longer than the hole is deep. Throws
  // contact::ModelError naming the model and what does not fit.
  static PegInHoleGeometry from_models(const contact::Polyhedron& peg, const contact::Polyhedron& block);

  // The block as convex pieces (bottom slab under the hole, four walls around it), whose union
  // is the block; for penetration checks.
  std::vector<AlignedBox> block_pieces() const;
};

// The shipped models and their geometry.
struct PegInHoleModels {
  contact::Polyhedron peg;
  contact::Polyhedron block;
  PegInHoleGeometry geometry;

  // Loads a part pair's folder (runtime::parts_dir): peg.off and block.off. Throws
  // contact::ModelError.
  static PegInHoleModels load(const std::filesystem::path& models_dir);
};

// How deep the peg at block_T_peg is inside the block: the largest, over the block's convex
// pieces, of the exact penetration depth of the peg's box into the piece (separating-axis
// test over the 15 axes of two boxes); 0 when they are apart or only touch. Metres.
double peg_penetration_m(const PegInHoleGeometry& geometry, const Eigen::Isometry3d& block_T_peg);

}  // namespace mitori::world

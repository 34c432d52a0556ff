// The models of a part pair as the world loads them, and how deep a posed peg is in the block.
// The pair's geometry itself is libs/parts (pair_geometry.hpp). Pure: Eigen, libs/contact,
// libs/parts.
#pragma once

#include <Eigen/Geometry>

#include <filesystem>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/parts/pair_geometry.hpp"

namespace mitori::world {

using parts::PairGeometry;

// The shipped models and their geometry.
struct PegInHoleModels {
  contact::Polyhedron peg;
  contact::Polyhedron block;
  PairGeometry geometry;

  // Loads a part pair's folder (runtime::parts_dir): peg.off and block.off. Throws
  // contact::ModelError.
  static PegInHoleModels load(const std::filesystem::path& models_dir);
};

// How deep the peg at block_T_peg is inside the block: the deepest of the peg's vertices and
// of points every 0.5 mm along its edges inside the block (block_depth_m), and of the block's
// convex edges (its outer edges, the hole's mouth, the chamfer's foot, the hole's bottom) inside
// the peg (peg_depth_m); 0 when they are apart or only touch. Exact where the deepest point
// is a vertex or lies on an edge (a face pushed flat into a face, a corner into a wall); where
// two edges cross inside the other solid it is a lower bound, short by at most the depth's
// change over 0.25 mm of edge (about 4 microns for a peg tilted 1 degree). Metres.
double peg_penetration_m(const PairGeometry& geometry, const Eigen::Isometry3d& block_T_peg);

}  // namespace mitori::world

// Splitting a plane region into convex pieces, for faces the model loader must get convex:
// a block's top face around its hole, the bottom of a through hole, the caps of an L (internal).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace mitori::parts {

// The region inside `outer` and, when `hole` is not empty, outside `hole` (both simple and
// counter-clockwise, the hole strictly inside), as convex counter-clockwise pieces. Each piece
// is a loop of indices into outer's points followed by hole's (hole point j is outer.size() + j);
// the pieces use no other points, so neighbouring faces in 3D share their edges exactly.
std::vector<std::vector<int>> convex_pieces(const std::vector<Eigen::Vector2d>& outer,
                                            const std::vector<Eigen::Vector2d>& hole = {});

}  // namespace mitori::parts

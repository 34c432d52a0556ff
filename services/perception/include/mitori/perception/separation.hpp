// Where one solid overlaps another: the grasped part and the object it touches cannot share
// space, whatever the camera sees. Inside the hole the peg's lower end is hidden and the
// fingers cover its top, so the few faces left in view let it tilt a degree or slide a few
// millimetres into the walls; its contact with the block is what pins it there. The matcher
// takes each overlap as a push of the part out of the other solid (thesis 3.4 corrects poses
// by contacts after recognition; this keeps perception from proposing impossible ones). Pure:
// Eigen and libs/contact.
#pragma once

#include <Eigen/Geometry>

#include <vector>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/contact/solid.hpp"
#include "mitori/perception/model_faces.hpp"

namespace mitori::perception {

// One overlap: `point` (world) on the moving part should move `depth` along `direction` to
// leave the other solid.
struct Overlap {
  Eigen::Vector3d point;
  Eigen::Vector3d direction;
  double depth = 0.0;
};

class Separation {
 public:
  // `spacing`: how far apart the points along both models' edges are, where overlaps are
  // looked for (an edge enters a solid before any face does).
  Separation(const contact::Polyhedron& moving, const contact::Polyhedron& fixed, double spacing = 0.004);

  // The overlaps deeper than `allowed_m` with the moving part at `world_T_moving` and the
  // fixed solid at `world_T_fixed`: the moving part's edge points inside the fixed solid, and
  // the fixed solid's edge points inside the moving part.
  std::vector<Overlap> overlaps(const Eigen::Isometry3d& world_T_moving, const Eigen::Isometry3d& world_T_fixed,
                                double allowed_m) const;
  // The deepest of them (0: none).
  double deepest(const Eigen::Isometry3d& world_T_moving, const Eigen::Isometry3d& world_T_fixed) const;

 private:
  ModelFaces moving_, fixed_;
  std::vector<Eigen::Vector3d> moving_samples_, fixed_samples_;  // each in its model's coordinates
};

}  // namespace mitori::perception

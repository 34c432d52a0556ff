// Simple scene parts that are not CAD models: the table the holed block stands on.
#pragma once

#include "mitori/contact/polyhedron.hpp"

#include <string>

namespace mitori::depth_camera {

// A validated box of size_x x size_y x size_z metres, with its origin at the centre of its
// bottom face and z up, like the shipped models (peg.off, holed_block.off): a table of
// thickness t placed at world z = -t has its top at z = 0, where the block stands.
// Throws contact::ModelError if a size is not finite and positive.
contact::Polyhedron make_box(double size_x_m, double size_y_m, double size_z_m, std::string name = "box");

}  // namespace mitori::depth_camera

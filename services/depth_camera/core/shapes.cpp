#include "mitori/depth_camera/shapes.hpp"

#include <cmath>
#include <utility>
#include <vector>

namespace mitori::depth_camera {

contact::Polyhedron make_box(double size_x_m, double size_y_m, double size_z_m, std::string name) {
  for (double s : {size_x_m, size_y_m, size_z_m}) {
    if (!std::isfinite(s) || !(s > 0))
      throw contact::ModelError(name + ": box sizes must be finite and positive, got " + std::to_string(size_x_m) +
                                " x " + std::to_string(size_y_m) + " x " + std::to_string(size_z_m));
  }
  const double hx = size_x_m / 2;
  const double hy = size_y_m / 2;
  std::vector<Eigen::Vector3d> v = {{-hx, -hy, 0},        {hx, -hy, 0},        {hx, hy, 0},        {-hx, hy, 0},
                                    {-hx, -hy, size_z_m}, {hx, -hy, size_z_m}, {hx, hy, size_z_m}, {-hx, hy, size_z_m}};
  // The faces of peg.off: counter-clockwise seen from outside.
  std::vector<std::vector<int>> f = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                     {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  return contact::Polyhedron::from_faces(std::move(name), std::move(v), std::move(f));
}

}  // namespace mitori::depth_camera

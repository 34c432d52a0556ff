// Ground-truth depth of polyhedral scenes: the CAD models (and a table box) at their world
// poses, seen by a pinhole camera at world_T_camera (frames: camera.hpp). Pure: Eigen only,
// no clock, no allocation per frame once the buffers have grown.
//
// The rule (README.md has the details):
//  - every convex face whose outward normal faces the camera (the camera centre strictly on the
//    outer side of the face's plane) is drawn; the others are culled (the models are closed,
//    so a back face is always hidden by a front face);
//  - a face is clipped, as a convex polygon, against the near plane z = near_m and against the
//    image borders (plus a margin), then split into a fan of triangles;
//  - a pixel belongs to a triangle when its centre lies inside the triangle (vertices snapped to
//    1/256 pixel, exact integer edge tests; a centre exactly on an edge shared by two
//    triangles belongs to exactly one of them, so there are no cracks and no double hits);
//  - its depth is z along the optical axis where the pixel's centre ray meets the face's
//    plane: 1/z is affine in (u, v), so this is exact ("perspective-correct") and needs no
//    interpolation; the nearest face wins (z-buffer over 1/z).
// Geometry in front of the near plane is cut away, not drawn as "too close": a solid that
// crosses the near plane is seen open, as in any rasterizer. The sensor's own minimum range
// (0.51 m) is far beyond any sensible near_m; StereoNoise applies it.
#pragma once

#include "mitori/contact/polyhedron.hpp"
#include "mitori/camera/pinhole.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace mitori::depth_camera {

struct RendererConfig {
  double near_m = 0.01;  // near clipping plane, along the optical axis

  // Empty if usable; otherwise why not (near_m must be finite and positive).
  std::string problem() const;
};

class DepthRenderer {
 public:
  static constexpr int32_t kBackground = -1;  // object id of a pixel without a return

  // Throws std::invalid_argument naming the problem of intrinsics or config.
  explicit DepthRenderer(const camera::Intrinsics& intrinsics, const RendererConfig& config = {});

  // Adds an object to the scene; returns its id (0, 1, ... in the order added).
  // Throws std::invalid_argument if the pose is not finite.
  int add_object(contact::Polyhedron model, const Eigen::Isometry3d& world_T_object = Eigen::Isometry3d::Identity());
  // Throw std::out_of_range for an unknown id, std::invalid_argument for a non-finite pose.
  void set_pose(int id, const Eigen::Isometry3d& world_T_object);
  void set_visible(int id, bool visible);  // hidden objects are not drawn (e.g. the background alone)

  int object_count() const { return static_cast<int>(objects_.size()); }
  const contact::Polyhedron& model(int id) const;
  const Eigen::Isometry3d& pose(int id) const;
  bool visible(int id) const;
  const camera::Intrinsics& intrinsics() const { return intrinsics_; }
  const RendererConfig& config() const { return config_; }
  size_t pixel_count() const { return intrinsics_.pixel_count(); }

  // Renders the scene seen from world_T_camera. depth_m gets z in metres (0 = no return);
  // object_id, if not empty, the id of the object seen at each pixel (kBackground where none).
  // Both row-major, pixel (u, v) at v * width + u, pixel_count() values. Throws
  // std::invalid_argument on a buffer of the wrong size or a non-finite camera pose.
  void render(const Eigen::Isometry3d& world_T_camera, std::span<float> depth_m, std::span<int32_t> object_id = {});
  // The same in whole millimetres (rounded; 0 = no return or beyond 65.535 m), the unit of
  // DepthFrame. No sensor range or noise: that is StereoNoise's job.
  void render_mm(const Eigen::Isometry3d& world_T_camera, std::span<uint16_t> depth_mm,
                 std::span<int32_t> object_id = {});

 private:
  struct Object {
    contact::Polyhedron model;
    Eigen::Isometry3d world_T_object;
    bool visible = true;
  };
  struct ClipVertex {
    Eigen::Vector3d p;     // camera frame
    uint32_t outside = 0;  // bit k set: outside clip plane k
  };

  const Object& object(int id) const;
  Object& object(int id);
  void check_buffers(const Eigen::Isometry3d& world_T_camera, size_t depth_size, size_t id_size) const;
  // Draws every object into inv_depth_ (1/z, 0 = nothing yet) and object_id.
  void rasterize(const Eigen::Isometry3d& world_T_camera, std::span<float> inv_depth, std::span<int32_t> object_id);
  void draw_polygon(const std::vector<Eigen::Vector3d>& polygon, const Eigen::Vector3d& normal_c, double offset_c,
                    int32_t id, std::span<float> inv_depth, std::span<int32_t> object_id);

  camera::Intrinsics intrinsics_;
  RendererConfig config_;
  std::vector<Object> objects_;
  std::array<Eigen::Vector4d, 5> clip_planes_;  // near, left, right, top, bottom: a . (p, 1) >= 0 inside
  // Per-frame scratch, kept to avoid allocating in steady state.
  std::vector<ClipVertex> camera_vertices_;
  std::vector<Eigen::Vector3d> polygon_;
  std::vector<Eigen::Vector3d> clipped_;
  std::vector<float> scratch_depth_;
};

}  // namespace mitori::depth_camera

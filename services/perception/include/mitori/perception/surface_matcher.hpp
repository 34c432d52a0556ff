// 3D template matching of a CAD model to measured points (thesis 3.3): an iterative closest
// point method whose correspondences are the closest points on the model's faces (not sampled
// model points), solved as a weighted least-squares problem, point to plane, with robust
// weights (Tukey's biweight over a scale estimated from the residuals), so that points of the
// demonstrator's fingers, of the other object or of noise pull the pose as little as possible.
// Only the faces turned toward the camera can have produced points, so only they are matched.
// Pure: Eigen and libs/contact.
#pragma once

#include <Eigen/Geometry>

#include <limits>
#include <vector>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/perception/model_faces.hpp"
#include "mitori/perception/separation.hpp"

namespace mitori::perception {

struct MatchOptions {
  int max_iterations = 30;
  // |q| (m and rad) below which the pose stands: a micrometre, a thousandth of the sensor's
  // noise (min_scale_m) and far below what a pose needs; a tighter one only adds iterations.
  double step_tolerance = 1e-6;
  double min_scale_m = 0.0005;  // the robust scale never goes below the sensor's noise ...
  // ... nor above this: close to the answer, points further off than a few sensor sigmas (the
  // fingers around the peg, 3-10 mm off its faces) are not the model, however many they are.
  // Infinite for a coarse start far from the answer, where every residual is large.
  double max_scale_m = std::numeric_limits<double>::infinity();
  double tukey_c = 4.685;        // Tukey's constant, in robust scales
  double max_distance_m = 0.02;  // points farther than this from the model are ignored
  // Points this far or more in front of the model along their camera ray are occluders (the
  // fingers around the part), left out of the fit; 0 keeps every point. Only meaningful close
  // to the answer: from a start centimetres off, every point may be in front.
  double occluder_margin_m = 0.0;
  // With an obstacle: each point where the model overlaps it deeper than `allowed_overlap_m`
  // pushes the model out as strongly as this many points on the surface pull it.
  double overlap_weight = 10.0;
  double allowed_overlap_m = 0.0002;
};

// A solid the model cannot enter (the object the grasped part touches), where it stands in
// this frame.
struct Obstacle {
  const Separation* separation = nullptr;
  Eigen::Isometry3d world_T_fixed = Eigen::Isometry3d::Identity();
};

struct MatchResult {
  Eigen::Isometry3d world_T_model = Eigen::Isometry3d::Identity();
  double fit_error_m = 0.0;  // RMS point-to-face distance of the inliers
  int inliers = 0;           // points with a non-zero weight at the end
  int iterations = 0;
  bool converged = false;
};

// Points in world coordinates; the camera position decides which faces are visible.
MatchResult match_surface(const contact::Polyhedron& model, const std::vector<Eigen::Vector3d>& points,
                          const Eigen::Isometry3d& initial_world_T_model, const Eigen::Vector3d& camera_position,
                          const MatchOptions& options = {}, const Obstacle* obstacle = nullptr);
// The same with the model's faces prepared once (a tracker matches the same model many times).
MatchResult match_surface(const ModelFaces& model, const std::vector<Eigen::Vector3d>& points,
                          const Eigen::Isometry3d& initial_world_T_model, const Eigen::Vector3d& camera_position,
                          const MatchOptions& options = {}, const Obstacle* obstacle = nullptr);

}  // namespace mitori::perception

// What the camera's rays say about a model pose, beyond the distances ICP minimises: a
// measured point lies on a ray from the camera, and everything on that ray before it is free
// space. So for a pose of the model:
//  - a point on the model's surface along its ray supports the pose;
//  - a point in front of the surface is an occluder (the demonstrator's fingers, the block's
//    wall in front of the peg): it neither supports nor contradicts the pose;
//  - a point behind the surface (the table seen where the model claims to be) contradicts it:
//    the ray went through where the model would be;
//  - a point whose ray misses the model is not explained by it.
// Thesis 3.3 matches points to faces only; with a hand around the part that lets a wrong pose
// that explains the fingers win. Pure: Eigen and libs/contact.
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <vector>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/perception/model_faces.hpp"

namespace mitori::perception {

struct FreeSpaceEvidence {
  int on_surface = 0;             // the object's points on the model's surface along their rays
  int occluded = 0;               // the object's points in front of it
  int seen_through = 0;           // points (the object's or the scene's) behind it
  int outside = 0;                // the object's points whose rays miss the model, near it
  int far = 0;                    // the object's points farther than the reach from the model: another
                                  // thing (the hand that let go), not evidence either way
  double occluder_depth_m = 0.0;  // how far in front of the surface the occluded points are (median)

  // The pose's support: points it explains, less those it contradicts, counted twice (a ray
  // seen through the model is evidence against the whole pose, a point on it evidence for it),
  // less half of the object's points near it it leaves unexplained (some of those are the
  // fingers beside the part, but a pose that fits the fingers leaves more of the part out).
  double score() const { return on_surface - 2.0 * seen_through - 0.5 * outside; }
  int near() const { return on_surface + occluded + seen_through + outside; }
};

// Where a ray from the camera first enters a model: for each point given in world coordinates,
// the fraction t of the camera-to-point segment at which the ray meets the model's surface
// (t < 1: the surface is nearer than the point), or nothing when the ray misses it.
class RayCaster {
 public:
  RayCaster(const ModelFaces& model, const Eigen::Isometry3d& world_T_model, const Eigen::Vector3d& camera);
  // `inset_m`: count only crossings this far inside a face's edges (a ray grazing the
  // silhouette is not evidence either way: the pose is off by a fraction of a pixel there).
  std::optional<double> entry(const Eigen::Vector3d& point_world, double inset_m = 0.0) const;
  // How far the point lies outside the model's bounding sphere (negative: inside).
  double beyond_bounds(const Eigen::Vector3d& point_world) const {
    return (model_T_world_ * point_world - centre_).norm() - radius_;
  }

 private:
  struct FrontFace {
    size_t face;
    double height;  // of its plane over the camera: offset - normal . camera
  };
  const ModelFaces& model_;
  Eigen::Isometry3d model_T_world_;
  Eigen::Vector3d camera_;              // in model coordinates
  std::vector<FrontFace> front_faces_;  // faces turned toward the camera
  Eigen::Vector3d centre_;              // the model's bounding sphere, model coordinates
  Eigen::Vector3d to_centre_;           // from the camera
  double radius_ = 0.0;
};

// `tolerance_m`: how far along the ray a point may be from the surface and still lie on it
// (a few sensor sigmas); a ray is only seen through the model when it crosses a face at least
// that far inside its edges. `scene_points` count only when seen through the model. Object
// points farther than `reach_m` outside the model's bounding sphere are counted as far.
FreeSpaceEvidence free_space_evidence(const ModelFaces& model, const Eigen::Isometry3d& world_T_model,
                                      const Eigen::Vector3d& camera, const std::vector<Eigen::Vector3d>& object_points,
                                      const std::vector<Eigen::Vector3d>& scene_points, double tolerance_m,
                                      double reach_m = 0.02);
inline FreeSpaceEvidence free_space_evidence(const contact::Polyhedron& model, const Eigen::Isometry3d& world_T_model,
                                             const Eigen::Vector3d& camera,
                                             const std::vector<Eigen::Vector3d>& object_points,
                                             const std::vector<Eigen::Vector3d>& scene_points, double tolerance_m,
                                             double reach_m = 0.02) {
  return free_space_evidence(ModelFaces(model), world_T_model, camera, object_points, scene_points, tolerance_m,
                             reach_m);
}

}  // namespace mitori::perception

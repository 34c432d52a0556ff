#include "mitori/perception/frame_perception.hpp"

namespace mitori::perception {

TrackerOptions grasped_tracker_options() {
  TrackerOptions o;
  o.tilts_rad = {0.0};  // the match turns the part from upright to how the hand holds it
  return o;
}

TrackerOptions environment_tracker_options() {
  TrackerOptions o;
  o.stands_on_table = true;
  return o;
}

FramePerception::FramePerception(contact::Polyhedron grasped, contact::Polyhedron environment,
                                 const Eigen::Isometry3d& world_T_camera, PerceptionOptions options)
    : grasped_model_(grasped),
      environment_model_(environment),
      world_T_camera_(world_T_camera),
      options_(std::move(options)),
      workers_(std::make_unique<WorkerPool>(options_.threads)),
      grasped_(std::move(grasped), options_.grasped),
      environment_(std::move(environment), options_.environment) {
  grasped_.keep_out_of(environment_model_);
  grasped_.use_workers(workers_.get());
  environment_.use_workers(workers_.get());
}

FrameOutcome FramePerception::process(std::span<const uint16_t> depth, const camera::Intrinsics& k,
                                      double depth_unit_m) {
  FrameOutcome out;
  const auto w = static_cast<int>(k.width), h = static_cast<int>(k.height);
  if (!segmenter_ || segmenter_->width() != w || segmenter_->height() != h) {
    segmenter_ = std::make_unique<Segmenter>(w, h, options_.segmentation);
    classes_.assign(depth.size(), PixelClass::kBackground);
    background_seen_ = 0;
    grasped_.reset();
    environment_.reset();
    out.restarted = true;
  }
  grasped_.set_sample_angle(grasped_point_stride(w) / k.fx);
  if (!segmenter_->has_background()) {
    // A restart may have put a kept background back; otherwise this frame is the empty scene.
    out.background_frame = true;
    segmenter_->add_background_frame(depth);
    if (++background_seen_ >= options_.background_frames) {
      segmenter_->finish_background();
      out.background_finished = true;
    }
    return out;
  }
  out.counts = segmenter_->classify(depth, classes_);

  // The grasped part's points, the environment object's, and the rest of the scene (the table
  // and whatever else returned light): each tracker gets the others as free-space evidence.
  auto& grasped_points = grasped_points_;
  auto& environment_points = environment_points_;
  auto& other_points = other_points_;
  grasped_points.clear();
  environment_points.clear();
  other_points.clear();
  const int stride = options_.point_stride > 0 ? options_.point_stride : point_stride_for(w);
  const int fine = grasped_point_stride(w);
  for (int v = 0; v < h; v += fine)
    for (int u = 0; u < w; u += fine) {
      const auto i = static_cast<size_t>(v * w + u);
      if (classes_[i] == PixelClass::kInvalid || depth[i] == 0) continue;
      const bool on_coarse_grid = u % stride == 0 && v % stride == 0;
      if (classes_[i] != PixelClass::kGrasped && !on_coarse_grid) continue;
      const Eigen::Vector3d p = world_T_camera_ * k.back_project(u, v, depth[i] * depth_unit_m);
      (classes_[i] == PixelClass::kGrasped       ? grasped_points
       : classes_[i] == PixelClass::kEnvironment ? environment_points
                                                 : other_points)
          .push_back(p);
    }
  const Eigen::Vector3d camera = world_T_camera_.translation();
  std::optional<Eigen::Isometry3d> environment_pose;
  if (const auto fit = environment_.update(environment_points, camera, other_points)) {
    out.environment = Sighting{*fit, environment_.evidence()};
    environment_pose = fit->world_T_model;
  }
  if (segmenter_->ready()) {
    // The grasped part's scene: everything else (the buffer kept, not reallocated per frame).
    scene_points_.assign(other_points.begin(), other_points.end());
    scene_points_.insert(scene_points_.end(), environment_points.begin(), environment_points.end());
    if (const auto fit = grasped_.update(grasped_points, camera, scene_points_, environment_pose))
      out.grasped = Sighting{*fit, grasped_.evidence()};
  }
  return out;
}

}  // namespace mitori::perception

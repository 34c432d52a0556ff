#include "perception_node.hpp"

#include <chrono>
#include <cmath>
#include <fstream>

#include "mitori/depth_camera/camera.hpp"
#include "mitori/depth_camera/cell.hpp"
#include "mitori/idl/geometry.hpp"
#include "mitori/runtime/data_files.hpp"

namespace mitori::perception {

namespace {

// A point of the cell, metres, from <key>_x/_y/_z.
Eigen::Vector3d point(runtime::ConfigMap& m, const std::string& key, const Eigen::Vector3d& fallback) {
  const auto p = m.triple(key, {fallback.x(), fallback.y(), fallback.z()}, -10, 10);
  return {p[0], p[1], p[2]};
}

contact::Polyhedron load_model(const std::string& dir, const std::string& name) {
  const std::filesystem::path d = dir.empty() ? runtime::models_dir() : std::filesystem::path(dir);
  return contact::Polyhedron::load(d / (name + ".off"));
}

TrackerOptions grasped_options() {
  TrackerOptions o;
  o.tilts_rad = {-0.15, 0.0, 0.15};  // a hand holds the peg roughly upright
  return o;
}

TrackerOptions environment_options() {
  TrackerOptions o;
  o.stands_on_table = true;
  return o;
}

}  // namespace

PerceptionConfig PerceptionConfig::from(runtime::ConfigMap& m) {
  PerceptionConfig c;
  c.camera_id = m.text("camera_id", c.camera_id, 32);
  c.grasped_object = m.text("grasped_object", c.grasped_object, 32);
  c.environment_object = m.text("environment_object", c.environment_object, 32);
  c.models_dir = m.text("models_dir", "", 4096);
  c.eye_m = point(m, "eye", depth_camera::kDefaultEye);
  c.target_m = point(m, "target", depth_camera::kDefaultTarget);
  c.background_frames = static_cast<int>(m.integer("background_frames", c.background_frames, 1, 1000));
  c.point_stride = static_cast<int>(m.integer("point_stride", c.point_stride, 0, 16));
  c.background_file = m.text("background_file", "-", 4096);
  if (c.background_file == "-") c.background_file.clear();
  return c;
}

PerceptionNode::PerceptionNode(PerceptionConfig config)
    : config_(std::move(config)),
      world_T_camera_(depth_camera::look_at(config_.eye_m, config_.target_m, Eigen::Vector3d::UnitZ())),
      grasped_(load_model(config_.models_dir, config_.grasped_object), grasped_options()),
      environment_(load_model(config_.models_dir, config_.environment_object), environment_options()) {}

void PerceptionNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  reader_.emplace(ctx.participant, "depth_frames");
  writer_.emplace(ctx.participant, "object_poses");
  ctx.dispatcher.on_data<mitori_sensing_DepthFrame>(
      *reader_, [this](const mitori_sensing_DepthFrame& f, const mesh::SampleInfo&) { on_frame(f); });
  ctx.log.info("matching {} (grasped) and {} (environment) in {}'s frames; the first {} frames are the empty scene",
               config_.grasped_object, config_.environment_object, config_.camera_id, config_.background_frames);
}

std::optional<std::string> PerceptionNode::frame_problem(const mitori_sensing_DepthFrame& f) const {
  const uint64_t pixels = static_cast<uint64_t>(f.width) * f.height;
  if (f.width == 0 || f.height == 0 || f.width > 4096 || f.height > 4096)
    return "size " + std::to_string(f.width) + "x" + std::to_string(f.height);
  if (pixels != f.depth._length)
    return std::to_string(f.width) + "x" + std::to_string(f.height) + " but " + std::to_string(f.depth._length) +
           " depth values";
  const auto& k = f.intrinsics;
  for (const double v : {k.fx, k.fy, k.cx, k.cy})
    if (!std::isfinite(v)) return "non-finite intrinsics";
  if (k.fx <= 0 || k.fy <= 0) return "intrinsics fx " + std::to_string(k.fx) + ", fy " + std::to_string(k.fy);
  if (!(f.depth_unit_m > 0) || !std::isfinite(f.depth_unit_m)) return "depth unit " + std::to_string(f.depth_unit_m);
  return std::nullopt;
}

void PerceptionNode::on_frame(const mitori_sensing_DepthFrame& f) {
  if (config_.camera_id != f.camera_id) return;
  if (const auto why = frame_problem(f)) {
    if (rejected_++ % 50 == 0) log_->warn("depth frame {} rejected ({} so far): {}", f.header.seq, rejected_, *why);
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  ++frames_;
  const auto w = static_cast<int>(f.width), h = static_cast<int>(f.height);
  const std::span<const uint16_t> depth(f.depth._buffer, f.depth._length);
  if (!segmenter_ || segmenter_->width() != w || segmenter_->height() != h) {
    segmenter_ = std::make_unique<Segmenter>(w, h, config_.segmentation);
    classes_.assign(depth.size(), PixelClass::kBackground);
    background_seen_ = 0;
    grasped_.reset();
    environment_.reset();
    if (load_background()) log_->info("background of {}x{} from {}", w, h, config_.background_file);
  }
  if (!segmenter_->has_background()) {
    segmenter_->add_background_frame(depth);
    if (++background_seen_ >= config_.background_frames) {
      segmenter_->finish_background();
      log_->info("background learnt from {} frames", background_seen_);
      save_background();
    }
    return;
  }
  segmenter_->classify(depth, classes_);
  depth_camera::Intrinsics k{f.width, f.height, f.intrinsics.fx, f.intrinsics.fy, f.intrinsics.cx, f.intrinsics.cy};
  std::vector<Eigen::Vector3d> grasped_points, environment_points;
  const int stride = config_.point_stride > 0 ? config_.point_stride : point_stride_for(w);
  for (int v = 0; v < h; v += stride)
    for (int u = 0; u < w; u += stride) {
      const auto i = static_cast<size_t>(v * w + u);
      if (classes_[i] != PixelClass::kGrasped && classes_[i] != PixelClass::kEnvironment) continue;
      const Eigen::Vector3d p = world_T_camera_ * k.back_project(u, v, depth[i] * static_cast<double>(f.depth_unit_m));
      (classes_[i] == PixelClass::kGrasped ? grasped_points : environment_points).push_back(p);
    }
  const Eigen::Vector3d camera = world_T_camera_.translation();
  if (const auto fit = environment_.update(environment_points, camera)) {
    publish(f, config_.environment_object, mitori_perception_ROLE_ENVIRONMENT, *fit);
    ++environment_poses_;
  }
  if (segmenter_->ready())
    if (const auto fit = grasped_.update(grasped_points, camera)) {
      publish(f, config_.grasped_object, mitori_perception_ROLE_GRASPED, *fit);
      ++grasped_poses_;
    }
  last_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The file: width and height as two uint32, then the depths (uint16, row-major), host order.
void PerceptionNode::save_background() const {
  if (config_.background_file.empty()) return;
  std::ofstream out(config_.background_file, std::ios::binary | std::ios::trunc);
  const uint32_t size[2] = {static_cast<uint32_t>(segmenter_->width()), static_cast<uint32_t>(segmenter_->height())};
  out.write(reinterpret_cast<const char*>(size), sizeof size);
  const auto& bg = segmenter_->background();
  out.write(reinterpret_cast<const char*>(bg.data()), static_cast<std::streamsize>(bg.size() * sizeof(uint16_t)));
  if (!out) log_->warn("could not write the background to {}", config_.background_file);
}

bool PerceptionNode::load_background() {
  if (config_.background_file.empty()) return false;
  std::ifstream in(config_.background_file, std::ios::binary);
  uint32_t size[2] = {0, 0};
  if (!in.read(reinterpret_cast<char*>(size), sizeof size)) return false;
  if (size[0] != static_cast<uint32_t>(segmenter_->width()) || size[1] != static_cast<uint32_t>(segmenter_->height())) {
    log_->warn("{} holds a {}x{} background, not {}x{}: learning a new one", config_.background_file, size[0], size[1],
               segmenter_->width(), segmenter_->height());
    return false;
  }
  std::vector<uint16_t> bg(static_cast<size_t>(size[0]) * size[1]);
  if (!in.read(reinterpret_cast<char*>(bg.data()), static_cast<std::streamsize>(bg.size() * sizeof(uint16_t))))
    return false;
  return segmenter_->set_background(std::move(bg));
}

void PerceptionNode::publish(const mitori_sensing_DepthFrame& f, const std::string& object,
                             mitori_perception_ObjectRole role, const MatchResult& fit) {
  mitori_perception_ObjectPose p{};
  idl::copy_bounded(p.object_id, object);
  p.header.stamp_ns = f.header.stamp_ns;
  p.header.seq = f.header.seq;  // pairs the objects of one frame
  idl::copy_bounded(p.header.frame_id, "world");
  p.role = role;
  p.world_T_object = idl::to_idl(fit.world_T_model);
  p.fit_error_m = fit.fit_error_m;
  p.inlier_count = static_cast<uint32_t>(fit.inliers);
  if (auto st = writer_->write(p); !st) log_->warn("pose write failed: {}", st.message());
}

runtime::ServiceHealth PerceptionNode::health() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%llu frames (last %.1f ms), %llu grasped and %llu environment poses, %llu rejected",
                static_cast<unsigned long long>(frames_), last_ms_, static_cast<unsigned long long>(grasped_poses_),
                static_cast<unsigned long long>(environment_poses_), static_cast<unsigned long long>(rejected_));
  return {rejected_ > 0, buf};
}

}  // namespace mitori::perception

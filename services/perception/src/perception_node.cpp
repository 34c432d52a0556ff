#include "perception_node.hpp"

#include <chrono>
#include <cmath>
#include <fstream>

#include "mitori/camera/pinhole.hpp"
#include "mitori/cell/calibration.hpp"
#include "mitori/bridge/geometry.hpp"
#include "mitori/runtime/data_files.hpp"

namespace mitori::perception {

PerceptionConfig PerceptionConfig::from(runtime::ConfigMap& m) {
  PerceptionConfig c;
  c.camera_id = m.text("camera_id", c.camera_id, 32);
  c.grasped_object = m.text("grasped_object", c.grasped_object, 32);
  c.environment_object = m.text("environment_object", c.environment_object, 32);
  c.parts_dir = runtime::read_parts(m);
  c.world_T_camera =
      cell::load_calibration(cell::configured_file(m.text("calibration", "", 4096), m.source(), cell::kCalibrationFile))
          .world_T_camera;
  c.options.background_frames = static_cast<int>(m.integer("background_frames", c.options.background_frames, 1, 1000));
  c.options.point_stride = static_cast<int>(m.integer("point_stride", c.options.point_stride, 0, 16));
  c.options.threads = static_cast<unsigned>(m.integer("threads", c.options.threads, 0, 64));
  c.background_file = m.text("background_file", "-", 4096);
  if (c.background_file == "-") c.background_file.clear();
  return c;
}

PerceptionNode::PerceptionNode(PerceptionConfig config)
    : config_(std::move(config)), world_T_camera_(config_.world_T_camera) {}

void PerceptionNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  reader_.emplace(ctx.participant, "depth_frames");
  writer_.emplace(ctx.participant, "object_poses");
  ctx.dispatcher.on_data<mitori_sensing_DepthFrame>(
      *reader_, [this](const mitori_sensing_DepthFrame& f, const mesh::SampleInfo&) {
        const std::lock_guard lock(mutex_);
        on_frame(f);
      });
  const std::lock_guard lock(mutex_);
  ensure_models();
  ctx.log.info("matching {} (grasped) and {} (environment) in {}'s frames; the first {} frames are the empty scene",
               config_.grasped_object, config_.environment_object, config_.camera_id,
               config_.options.background_frames);
}

void PerceptionNode::tick(std::chrono::steady_clock::time_point) {
  const std::lock_guard lock(mutex_);
  ensure_models();  // a fixed model file is picked up without waiting for a frame
}

bool PerceptionNode::ensure_models() {
  return perception_ || model_setup_.attempt(
                            [&] {
                              perception_.emplace(contact::Polyhedron::load(config_.parts_dir / "peg.off"),
                                                  contact::Polyhedron::load(config_.parts_dir / "block.off"),
                                                  world_T_camera_, config_.options);
                            },
                            *log_, std::chrono::steady_clock::now());
}

void PerceptionNode::reject(uint64_t seq, const std::string& why) {
  if (!rejections_.note(why, std::chrono::steady_clock::now())) return;
  const auto so_far = rejections_.count();
  if (rejections_.unlogged() == 0)
    log_->warn("depth frame {} rejected ({} so far): {}", seq, so_far, why);
  else
    log_->warn("depth frame {} rejected ({} so far, {} more like it since the last report): {}", seq, so_far,
               rejections_.unlogged(), why);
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
  const camera::Intrinsics intrinsics{f.width, f.height, k.fx, k.fy, k.cx, k.cy};
  if (auto why = intrinsics.problem(); !why.empty()) return "intrinsics: " + why;  // e.g. the principal point
  if (!(f.depth_unit_m > 0) || !std::isfinite(f.depth_unit_m)) return "depth unit " + std::to_string(f.depth_unit_m);
  return std::nullopt;
}

void PerceptionNode::on_frame(const mitori_sensing_DepthFrame& f) {
  if (config_.camera_id != f.camera_id) return;
  if (const auto why = frame_problem(f)) return reject(f.header.seq, *why);
  if (!ensure_models()) return reject(f.header.seq, "no model: " + model_setup_.problem());
  const auto start = std::chrono::steady_clock::now();
  ++frames_;
  const camera::Intrinsics k{f.width, f.height, f.intrinsics.fx, f.intrinsics.fy, f.intrinsics.cx, f.intrinsics.cy};
  const auto out = perception_->process(std::span<const uint16_t>(f.depth._buffer, f.depth._length), k, f.depth_unit_m);
  if (out.restarted && frames_ > 1) log_->warn("frames are now {}x{}: learning the scene again", f.width, f.height);
  if (out.restarted && load_background())
    log_->info("background of {}x{} from {}", f.width, f.height, config_.background_file);
  if (out.background_finished) {
    log_->info("background learnt from {} frames", config_.options.background_frames);
    save_background();
  }
  if (out.environment) {
    publish(f, config_.environment_object, mitori_perception_ROLE_ENVIRONMENT, out.environment->fit);
    ++environment_poses_;
  }
  if (out.grasped) {
    publish(f, config_.grasped_object, mitori_perception_ROLE_GRASPED, out.grasped->fit);
    ++grasped_poses_;
  }
  last_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The file: width and height as two uint32, then the depths (uint16, row-major), host order.
void PerceptionNode::save_background() const {
  if (config_.background_file.empty()) return;
  std::ofstream out(config_.background_file, std::ios::binary | std::ios::trunc);
  const Segmenter& segmenter = *perception_->segmenter();
  const uint32_t size[2] = {static_cast<uint32_t>(segmenter.width()), static_cast<uint32_t>(segmenter.height())};
  out.write(reinterpret_cast<const char*>(size), sizeof size);
  const auto& bg = segmenter.background();
  out.write(reinterpret_cast<const char*>(bg.data()), static_cast<std::streamsize>(bg.size() * sizeof(uint16_t)));
  if (!out) log_->warn("could not write the background to {}", config_.background_file);
}

bool PerceptionNode::load_background() {
  if (config_.background_file.empty()) return false;
  Segmenter& segmenter = *perception_->segmenter();
  std::ifstream in(config_.background_file, std::ios::binary);
  uint32_t size[2] = {0, 0};
  if (!in.read(reinterpret_cast<char*>(size), sizeof size)) return false;
  if (size[0] != static_cast<uint32_t>(segmenter.width()) || size[1] != static_cast<uint32_t>(segmenter.height())) {
    log_->warn("{} holds a {}x{} background, not {}x{}: learning a new one", config_.background_file, size[0], size[1],
               segmenter.width(), segmenter.height());
    return false;
  }
  std::vector<uint16_t> bg(static_cast<size_t>(size[0]) * size[1]);
  if (!in.read(reinterpret_cast<char*>(bg.data()), static_cast<std::streamsize>(bg.size() * sizeof(uint16_t))))
    return false;
  return segmenter.set_background(std::move(bg));
}

void PerceptionNode::publish(const mitori_sensing_DepthFrame& f, const std::string& object,
                             mitori_perception_ObjectRole role, const MatchResult& fit) {
  mitori_perception_ObjectPose p{};
  idl::copy_bounded(p.object_id, object);
  p.header.stamp_ns = f.header.stamp_ns;
  p.header.seq = f.header.seq;  // pairs the objects of one frame
  idl::copy_bounded(p.header.frame_id, "world");
  p.role = role;
  p.world_T_object = bridge::to_idl(fit.world_T_model);
  p.fit_error_m = fit.fit_error_m;
  p.inlier_count = static_cast<uint32_t>(fit.inliers);
  if (auto st = writer_->write(p); !st) log_->warn("pose write failed: {}", st.message());
}

runtime::ServiceHealth PerceptionNode::health() const {
  const std::lock_guard lock(mutex_);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%llu frames (last %.1f ms), %llu grasped and %llu environment poses, %llu rejected",
                static_cast<unsigned long long>(frames_), last_ms_, static_cast<unsigned long long>(grasped_poses_),
                static_cast<unsigned long long>(environment_poses_),
                static_cast<unsigned long long>(rejections_.count()));
  // The model problem first (the detail is bounded), and named once.
  const std::string no_model = "no model: " + model_setup_.problem();
  std::string detail = model_setup_.problem().empty() ? buf : no_model + "; " + buf;
  const auto& last = rejections_.last();
  if (rejections_.count() > 0) detail += " (last: " + (last == no_model ? "no model" : last) + ")";
  return {rejections_.count() > 0 || !model_setup_.problem().empty(), detail};
}

}  // namespace mitori::perception

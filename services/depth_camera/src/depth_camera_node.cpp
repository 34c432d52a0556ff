#include "depth_camera_node.hpp"

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "mitori/depth_camera/shapes.hpp"
#include "mitori/bridge/geometry.hpp"
#include "mitori/runtime/data_files.hpp"

namespace mitori::depth_camera {

namespace {

// make_box has its origin at the bottom face's centre; the truth gives the box's centre.
Eigen::Isometry3d centred(const Eigen::Isometry3d& world_T_centre, const Eigen::Vector3d& size) {
  return world_T_centre * Eigen::Translation3d(0, 0, -size.z() / 2);
}

// The fields of a frame that stay the same from frame to frame; depth borrows depth_mm.
void init_frame(mitori_sensing_DepthFrame& frame, const DepthCameraConfig& config, const camera::Intrinsics& k,
                std::vector<uint16_t>& depth_mm) {
  idl::copy_bounded(frame.camera_id, config.camera_id);
  idl::copy_bounded(frame.header.frame_id, config.frame_id);
  frame.width = k.width;
  frame.height = k.height;
  frame.intrinsics = {k.fx, k.fy, k.cx, k.cy};
  frame.depth_unit_m = static_cast<float>(ImageFolder::kFrameUnitM);  // millimetres
  frame.min_valid_m = static_cast<float>(config.noise.min_valid_m);
  frame.max_valid_m = static_cast<float>(config.noise.max_valid_m);
  idl::borrow_sequence(frame.depth, std::span<uint16_t>(depth_mm));
}

// Stamps the frame, counts it in seq and writes it; true if written.
bool publish(mesh::Writer<mitori_sensing_DepthFrame>& writer, mitori_sensing_DepthFrame& frame) {
  frame.header.stamp_ns = dds_time();
  ++frame.header.seq;
  return writer.write(frame).ok();
}

// Why an image of `k` does not fit a DepthFrame, or nothing.
std::optional<std::string> frame_size_problem(const camera::Intrinsics& k) {
  if (k.pixel_count() <= mitori_sensing_MAX_DEPTH_PIXELS) return std::nullopt;
  return std::to_string(k.width) + " x " + std::to_string(k.height) + " is more than the " +
         std::to_string(mitori_sensing_MAX_DEPTH_PIXELS) + " pixels a DepthFrame holds";
}

std::chrono::nanoseconds period_of(double rate_hz) {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(1e9 / rate_hz)));
}

}  // namespace

DepthCameraConfig DepthCameraConfig::from(runtime::ConfigMap& m) {
  DepthCameraConfig c;
  c.config_file = m.source();
  const std::string source = m.text("source", "render", 16);
  if (source == "folder") {
    c.source = FrameSource::kFolder;
  } else if (source != "render") {
    throw runtime::ConfigError(m.source() + ": field 'source', value '" + source + "': must be render or folder");
  }
  // Optional paths are absent keys (text() rejects an empty value).
  const std::string folder = m.text("folder", "", 4096);
  const std::string intrinsics_file = m.text("intrinsics_file", "", 4096);
  c.folder.depth_unit_m = m.number("depth_unit_m", c.folder.depth_unit_m, 1e-6, 1.0);
  c.folder.loop = m.flag("loop", c.folder.loop);
  if (c.source == FrameSource::kFolder && folder.empty())
    throw runtime::ConfigError(m.source() + ": field 'folder' is missing: source 'folder' needs the folder of images");
  if (c.source == FrameSource::kRender) {
    // Most likely a forgotten `source: folder`: say so rather than render instead.
    for (const auto& [key, value] : {std::pair{"folder", folder}, std::pair{"intrinsics_file", intrinsics_file}})
      if (!value.empty())
        throw runtime::ConfigError(m.source() + ": field '" + key + "', value '" + value +
                                   "': only used with source: folder (source is render)");
  }
  c.folder.folder = folder;
  c.intrinsics_file = intrinsics_file;
  c.camera_id = m.text("camera_id", c.camera_id, 32);
  c.world_id = m.text("world_id", c.world_id, 32);
  c.frame_id = m.text("frame_id", c.frame_id, 32);
  c.parts_dir = runtime::read_parts(m);
  c.rate_hz = m.number("rate_hz", c.rate_hz, 0.1, 120.0);
  const auto calibration_file =
      cell::configured_file(m.text("calibration", "", 4096), m.source(), cell::kCalibrationFile);
  c.calibration = cell::load_calibration(calibration_file);
  if (const auto why = frame_size_problem(c.calibration.intrinsics); why && c.source == FrameSource::kRender)
    throw runtime::ConfigError(calibration_file.string() + ": intrinsics: " + *why);
  c.noise.sigma_at_1m_m = m.number("sigma_at_1m_m", c.noise.sigma_at_1m_m, 0.0, 0.05);
  c.noise.min_valid_m = m.number("min_valid_m", c.noise.min_valid_m, 0.01, 100.0);
  c.noise.max_valid_m = m.number("max_valid_m", c.noise.max_valid_m, 0.01, 100.0);
  c.seed = static_cast<uint64_t>(m.integer("seed", 1, 0, INT64_MAX));
  if (const auto why = c.noise.problem(); !why.empty()) throw runtime::ConfigError(m.source() + ": " + why);
  return c;
}

DepthCameraNode::DepthCameraNode(DepthCameraConfig config)
    : config_(std::move(config)),
      intrinsics_(config_.calibration.intrinsics),
      world_T_camera_(config_.calibration.world_T_camera),
      renderer_(intrinsics_),
      noise_(intrinsics_, config_.noise, config_.seed),
      true_m_(intrinsics_.pixel_count()),
      depth_mm_(intrinsics_.pixel_count()) {
  const std::filesystem::path& models = config_.parts_dir;
  // The table the block stands on: its top at z = 0.
  renderer_.add_object(make_box(1.2, 1.2, 0.05, "table"), Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.05)));
  block_id_ = renderer_.add_object(contact::Polyhedron::load(models / "block.off"));
  peg_id_ = renderer_.add_object(contact::Polyhedron::load(models / "peg.off"));
  renderer_.set_visible(block_id_, false);
  renderer_.set_visible(peg_id_, false);
  init_frame(frame_, config_, intrinsics_, depth_mm_);
}

void DepthCameraNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  truth_reader_.emplace(ctx.participant, "world_truth");
  writer_.emplace(ctx.participant, "depth_frames");
  ctx.dispatcher.on_data<mitori_sim_WorldTruth>(
      *truth_reader_, [this](const mitori_sim_WorldTruth& t, const mesh::SampleInfo&) { on_truth(t); });
  ctx.log.info("{}x{} depth frames at {} Hz from ({:.2f}, {:.2f}, {:.2f}) m on depth_frames", intrinsics_.width,
               intrinsics_.height, config_.rate_hz, world_T_camera_.translation().x(),
               world_T_camera_.translation().y(), world_T_camera_.translation().z());
}

void DepthCameraNode::on_truth(const mitori_sim_WorldTruth& t) {
  // Another world on the mesh (the robot cell's) is not this camera's scene.
  if (!config_.world_id.empty() && config_.world_id != t.world_id) return;
  Scene s;
  for (uint32_t i = 0; i < t.objects._length; ++i) {
    const auto& o = t.objects._buffer[i];
    if (const auto why = bridge::pose_problem(o.world_T_object)) {
      if (truth_rejected_++ % 100 == 0)
        log_->warn("world_truth rejected ({} so far): {} has {}", truth_rejected_, o.object_id, *why);
      return;
    }
    const std::string id = o.object_id;
    if (id == "peg") {
      s.peg = bridge::from_idl(o.world_T_object);
      s.peg_in_view = o.in_view;
    } else if (id == "holed_block") {
      s.block = bridge::from_idl(o.world_T_object);
      s.block_in_view = o.in_view;
    }
  }
  if (bridge::pose_problem(t.world_T_occluder)) {
    ++truth_rejected_;
    return;
  }
  s.occluder = bridge::from_idl(t.world_T_occluder);
  s.occluder_size = bridge::from_idl(t.occluder_size_m);
  s.occluder_in_view = t.occluder_in_view && s.occluder_size.minCoeff() > 0;
  s.known = true;
  const std::lock_guard lock(scene_mutex_);
  scene_ = s;
}

std::chrono::nanoseconds DepthCameraNode::tick_period() const { return period_of(config_.rate_hz); }

void DepthCameraNode::tick(std::chrono::steady_clock::time_point) {
  Scene s;
  {
    const std::lock_guard lock(scene_mutex_);
    s = scene_;
  }
  if (!s.known) return;  // nothing to see before the world says what there is
  renderer_.set_visible(block_id_, s.block_in_view);
  renderer_.set_pose(block_id_, s.block);
  renderer_.set_visible(peg_id_, s.peg_in_view);
  if (s.peg_in_view) renderer_.set_pose(peg_id_, s.peg);
  if (s.occluder_in_view && !s.occluder_size.isApprox(occluder_built_size_)) {
    if (occluder_id_ < 0)
      occluder_id_ =
          renderer_.add_object(make_box(s.occluder_size.x(), s.occluder_size.y(), s.occluder_size.z(), "hand"));
    occluder_built_size_ = s.occluder_size;
  }
  if (occluder_id_ >= 0) {
    renderer_.set_visible(occluder_id_, s.occluder_in_view);
    if (s.occluder_in_view) renderer_.set_pose(occluder_id_, centred(s.occluder, s.occluder_size));
  }
  renderer_.render(world_T_camera_, true_m_);
  noise_.apply(true_m_, depth_mm_);
  if (publish(*writer_, frame_)) ++written_;
}

runtime::ServiceHealth DepthCameraNode::health() const {
  return {truth_rejected_ > 0,
          std::to_string(written_) + " frames written, " + std::to_string(truth_rejected_) + " truth samples rejected"};
}

// ---------------------------------------------------------------------------------------------
// source: folder

FolderPlaybackNode::FolderPlaybackNode(DepthCameraConfig config)
    : config_(std::move(config)),
      intrinsics_file_(config_.intrinsics_file.empty() ? config_.folder.folder / "intrinsics.yaml"
                                                       : config_.intrinsics_file) {
  const auto setup_error = [this](const std::string& field, const std::string& why) {
    return runtime::ConfigError(config_.config_file + ": field '" + field + "': " + why);
  };
  // The folder first: without it, its default intrinsics file is not there either.
  try {
    static_cast<void>(list_images(config_.folder.folder));
  } catch (const FolderError& e) {
    throw setup_error("folder", e.what());
  }
  camera::Intrinsics intrinsics;
  try {
    intrinsics = load_intrinsics(intrinsics_file_);
  } catch (const FolderError& e) {
    throw setup_error("intrinsics_file", e.what());
  }
  if (const auto why = frame_size_problem(intrinsics))
    throw setup_error("intrinsics_file", intrinsics_file_.string() + ": " + *why);
  try {
    folder_.emplace(config_.folder, intrinsics);
  } catch (const FolderError& e) {
    throw setup_error("folder", e.what());
  }
  depth_mm_.resize(intrinsics.pixel_count());
  init_frame(frame_, config_, intrinsics, depth_mm_);
}

void FolderPlaybackNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  writer_.emplace(ctx.participant, "depth_frames");
  const camera::Intrinsics& k = folder_->intrinsics();
  ctx.log.info(
      "playing {} images of {} ({}x{}, fx {} fy {} cx {} cy {} from {}; {} m a count) at {} Hz on "
      "depth_frames, loop {}",
      folder_->files().size(), config_.folder.folder.string(), k.width, k.height, k.fx, k.fy, k.cx, k.cy,
      intrinsics_file_.string(), config_.folder.depth_unit_m, config_.rate_hz, config_.folder.loop);
}

std::chrono::nanoseconds FolderPlaybackNode::tick_period() const { return period_of(config_.rate_hz); }

void FolderPlaybackNode::tick(std::chrono::steady_clock::time_point) {
  if (folder_->finished()) return;
  const FolderStep step = folder_->next(depth_mm_);
  if (step.kind == FolderStep::Kind::kFrame) {
    if (publish(*writer_, frame_)) ++written_;
  } else if (step.kind == FolderStep::Kind::kSkipped) {
    on_skipped(step);
  }
  if (folder_->completed_passes() > announced_passes_) on_pass_completed();
}

void FolderPlaybackNode::on_skipped(const FolderStep& step) {
  last_problem_ = step.file.filename().string() + ": " + step.problem;
  // Every bad image once; when looping over them again, every 100th skip.
  if (folder_->completed_passes() == 0 || folder_->skipped() % 100 == 1)
    log_->warn("skipped image {} ({} skipped so far): {}", step.file.string(), folder_->skipped(), step.problem);
}

void FolderPlaybackNode::on_pass_completed() {
  const bool first = announced_passes_ == 0;
  announced_passes_ = folder_->completed_passes();
  if (folder_->finished()) {
    log_->info("end of the folder: {} frames written, {} images skipped; loop is off, no more frames are published",
               written_, folder_->skipped());
  } else if (first) {
    log_->info("end of the folder: {} frames written, {} images skipped; looping from the first image", written_,
               folder_->skipped());
  }
}

runtime::ServiceHealth FolderPlaybackNode::health() const {
  std::string detail;
  if (folder_->finished()) detail = "end of the folder, loop off: no more frames; ";
  detail += std::to_string(written_) + " frames written from " + std::to_string(folder_->files().size()) + " images";
  if (config_.folder.loop) detail += ", pass " + std::to_string(folder_->completed_passes() + 1);
  detail += ", " + std::to_string(folder_->skipped()) + " skipped";
  if (!last_problem_.empty()) detail += " (last: " + last_problem_ + ")";
  return {folder_->skipped() > 0, detail};
}

std::unique_ptr<runtime::Service> make_node(DepthCameraConfig config) {
  if (config.source == FrameSource::kFolder) return std::make_unique<FolderPlaybackNode>(std::move(config));
  return std::make_unique<DepthCameraNode>(std::move(config));
}

}  // namespace mitori::depth_camera

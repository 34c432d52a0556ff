// The world service (simulation): owns the truth of the thesis's peg-in-hole scene and plays a
// person's demonstration, publishing the true poses on world_truth (simulation topic: only the
// simulated sensors and scoring read it) and telling demonstration_events when the
// demonstration starts and ends. Two lead-ins come first: the empty table (perception learns its
// background), then the holed block alone (perception learns what stays), as when a person
// sets the block down and walks up to the table.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "mitori/mesh/writer.hpp"
#include "mitori/mesh/discovery.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/service.hpp"
#include "mitori/world/demonstration.hpp"

namespace mitori::world {

struct WorldConfig {
  std::string world_id = "sim";
  std::filesystem::path parts_dir;  // the part pair (runtime::parts_dir)
  uint64_t seed = 1;
  double rate_hz = 60.0;  // truth samples per second
  // The timeline starts once the scene is watched (depth_frames has a writer, the camera, and a
  // reader while object_poses has a writer, perception; demonstration_events a reader, task
  // recognition), or after this long without them (0: at once).
  double wait_for_observers_s = 10.0;
  double empty_scene_s = 1.0;  // nothing on the table
  double lead_in_s = 2.5;      // then only the block in view
  double time_scale = 1.0;     // 2: the demonstration runs twice as fast as real time
  bool show_hand = true;       // false: no occluding fingers (to measure what they cost)
  DemonstrationConfig demonstration;

  static WorldConfig from(runtime::ConfigMap& map);
};

class WorldNode final : public runtime::Service {
 public:
  explicit WorldNode(WorldConfig config);

  void configure(runtime::Context& ctx) override;
  void activate() override;
  void tick(std::chrono::steady_clock::time_point now) override;
  std::chrono::nanoseconds tick_period() const override;
  runtime::ServiceHealth health() const override;

 private:
  void publish_event(mitori_sim_DemonstrationEventKind kind);

  WorldConfig config_;
  PegInHoleModels models_;
  Demonstration demonstration_;
  std::optional<mesh::Writer<mitori_sim_WorldTruth>> truth_writer_;
  std::optional<mesh::Writer<mitori_sim_DemonstrationEvent>> event_writer_;
  std::optional<mesh::Discovery> discovery_;  // until the timeline starts
  mitori_sim_WorldTruth truth_{};
  mitori_sim_ObjectTruth objects_[2]{};
  spdlog::logger* log_ = nullptr;
  bool observed(std::chrono::steady_clock::time_point now);

  std::chrono::steady_clock::time_point activated_{};
  std::optional<std::chrono::steady_clock::time_point> started_;
  bool announced_start_ = false;
  bool announced_end_ = false;
  uint64_t written_ = 0;
  uint64_t write_failures_ = 0;
};

}  // namespace mitori::world

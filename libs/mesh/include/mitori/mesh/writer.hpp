// A typed writer for one catalogue topic.
#pragma once

#include <chrono>
#include <string>

#include "mitori/idl/traits.hpp"
#include "mitori/mesh/participant.hpp"
#include "mitori/mesh/qos.hpp"
#include "mitori/mesh/status.hpp"
#include "mitori/mesh/wait.hpp"

namespace mitori::mesh {

struct EndpointOptions {
  // Another profile than the catalogue's, by name (benchmarks, tests, tools that must match a
  // peer). Empty means the catalogue's profile.
  std::string profile;
};

template <idl::TopicData T>
class Writer {
 public:
  Writer(const Participant& participant, const std::string& topic, const EndpointOptions& options = {})
      : topic_name_(topic) {
    auto b = participant.bind_topic(topic, idl::TopicType<T>::descriptor(), qos::Role::kWriter, options.profile);
    profile_ = std::move(b.profile);
    topic_ = std::move(b.topic);
    writer_ = Entity(MITORI_DDS(dds_create_writer(participant.handle(), topic_.get(), b.qos.get(), nullptr)));
    MITORI_DDS(dds_set_status_mask(writer_.get(), kWriterStatusMask));
  }

  Status write(const T& sample) { return Status(dds_write(writer_.get(), &sample)); }
  // Writes with an explicit source timestamp (replay, simulated time).
  Status write(const T& sample, dds_time_t source_time) {
    return Status(dds_write_ts(writer_.get(), &sample, source_time));
  }
  // Ends the instance the sample's key names (readers see it disposed).
  Status dispose(const T& key_sample) { return Status(dds_dispose(writer_.get(), &key_sample)); }
  // Manual liveliness without writing (only meaningful for manual_by_topic profiles).
  Status assert_liveliness() { return Status(dds_assert_liveliness(writer_.get())); }

  // Counted without touching the matched status, so a Dispatcher still sees every change.
  uint32_t matched_readers() const {
    return static_cast<uint32_t>(MITORI_DDS(dds_get_matched_subscriptions(writer_.get(), nullptr, 0)));
  }

  // Waits until at least `count` readers match; false on timeout.
  bool wait_for_readers(uint32_t count, std::chrono::nanoseconds timeout) const {
    return wait_until([&] { return matched_readers() >= count; }, timeout);
  }

  dds_entity_t handle() const { return writer_.get(); }
  const std::string& topic_name() const { return topic_name_; }
  const std::string& profile() const { return profile_; }

 private:
  std::string topic_name_;
  std::string profile_;
  Entity topic_;  // declared before writer_: destroyed after it
  Entity writer_;
};

}  // namespace mitori::mesh

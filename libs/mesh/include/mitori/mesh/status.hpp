// The DDS statuses users need, as C++ events. Delivered by a Dispatcher, never on a Cyclone
// thread.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <string>
#include <variant>

namespace mitori::mesh {

enum class Side { kWriter, kReader };

// A reader or writer on the other side started or stopped matching.
struct MatchedEvent {
  Side side;
  uint32_t total;
  int32_t current;
  int32_t current_change;
};

// An instance went longer than the deadline without a sample.
struct DeadlineMissedEvent {
  Side side;
  uint32_t total;
  int32_t change;
  dds_instance_handle_t instance;
};

// Reader side: a matched writer became alive or not alive (crashed, stalled, deleted).
struct LivelinessChangedEvent {
  uint32_t alive;
  uint32_t not_alive;
  int32_t alive_change;
  int32_t not_alive_change;
  dds_instance_handle_t publication;
};

// Writer side: this writer failed to assert its liveliness in time.
struct LivelinessLostEvent {
  uint32_t total;
  int32_t change;
};

// Reader side: samples that never arrived (gaps in a best-effort stream, lost repairs).
struct SampleLostEvent {
  uint32_t total;
  int32_t change;
};

// Reader side: samples that arrived but did not fit the reader's resource limits.
struct SampleRejectedEvent {
  uint32_t total;
  int32_t change;
  std::string reason;
};

// A peer was found whose QoS does not match; `policy` is the last offending policy.
struct IncompatibleQosEvent {
  Side side;
  uint32_t total;
  int32_t change;
  std::string policy;
};

using StatusEvent = std::variant<MatchedEvent, DeadlineMissedEvent, LivelinessChangedEvent, LivelinessLostEvent,
                                 SampleLostEvent, SampleRejectedEvent, IncompatibleQosEvent>;

// The status bits a Dispatcher watches on writers and readers.
inline constexpr uint32_t kWriterStatusMask = DDS_PUBLICATION_MATCHED_STATUS | DDS_OFFERED_DEADLINE_MISSED_STATUS |
                                              DDS_LIVELINESS_LOST_STATUS | DDS_OFFERED_INCOMPATIBLE_QOS_STATUS;
inline constexpr uint32_t kReaderStatusMask = DDS_SUBSCRIPTION_MATCHED_STATUS | DDS_REQUESTED_DEADLINE_MISSED_STATUS |
                                              DDS_LIVELINESS_CHANGED_STATUS | DDS_SAMPLE_LOST_STATUS |
                                              DDS_SAMPLE_REJECTED_STATUS | DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS;

// Takes (reads and resets) every changed status of `entity` in its side's mask and hands
// each to `fn` as an event. Throws DdsError if the entity is gone.
void take_status_events(dds_entity_t entity, Side side, const std::function<void(const StatusEvent&)>& fn);

std::string describe(const StatusEvent& e);

}  // namespace mitori::mesh

#include "mitori/mesh/status.hpp"

#include <sstream>

#include "mitori/mesh/error.hpp"
#include "mitori/mesh/qos.hpp"

namespace mitori::mesh {

namespace {

const char* rejected_reason(dds_sample_rejected_status_kind k) {
  switch (k) {
    case DDS_NOT_REJECTED: return "not rejected";
    case DDS_REJECTED_BY_INSTANCES_LIMIT: return "instances limit";
    case DDS_REJECTED_BY_SAMPLES_LIMIT: return "samples limit";
    case DDS_REJECTED_BY_SAMPLES_PER_INSTANCE_LIMIT: return "samples per instance limit";
  }
  return "unknown";
}

}  // namespace

void take_status_events(dds_entity_t entity, Side side, const std::function<void(const StatusEvent&)>& fn) {
  const uint32_t mask = side == Side::kWriter ? kWriterStatusMask : kReaderStatusMask;
  uint32_t changed = 0;
  MITORI_DDS(dds_take_status(entity, &changed, mask));
  if (side == Side::kWriter) {
    if (changed & DDS_PUBLICATION_MATCHED_STATUS) {
      dds_publication_matched_status_t s{};
      MITORI_DDS(dds_get_publication_matched_status(entity, &s));
      fn(MatchedEvent{side, s.total_count, static_cast<int32_t>(s.current_count), s.current_count_change});
    }
    if (changed & DDS_OFFERED_DEADLINE_MISSED_STATUS) {
      dds_offered_deadline_missed_status_t s{};
      MITORI_DDS(dds_get_offered_deadline_missed_status(entity, &s));
      fn(DeadlineMissedEvent{side, s.total_count, s.total_count_change, s.last_instance_handle});
    }
    if (changed & DDS_LIVELINESS_LOST_STATUS) {
      dds_liveliness_lost_status_t s{};
      MITORI_DDS(dds_get_liveliness_lost_status(entity, &s));
      fn(LivelinessLostEvent{s.total_count, s.total_count_change});
    }
    if (changed & DDS_OFFERED_INCOMPATIBLE_QOS_STATUS) {
      dds_offered_incompatible_qos_status_t s{};
      MITORI_DDS(dds_get_offered_incompatible_qos_status(entity, &s));
      fn(IncompatibleQosEvent{side, s.total_count, s.total_count_change,
                              policy_name(static_cast<dds_qos_policy_id_t>(s.last_policy_id))});
    }
    return;
  }
  if (changed & DDS_SUBSCRIPTION_MATCHED_STATUS) {
    dds_subscription_matched_status_t s{};
    MITORI_DDS(dds_get_subscription_matched_status(entity, &s));
    fn(MatchedEvent{side, s.total_count, static_cast<int32_t>(s.current_count), s.current_count_change});
  }
  if (changed & DDS_REQUESTED_DEADLINE_MISSED_STATUS) {
    dds_requested_deadline_missed_status_t s{};
    MITORI_DDS(dds_get_requested_deadline_missed_status(entity, &s));
    fn(DeadlineMissedEvent{side, s.total_count, s.total_count_change, s.last_instance_handle});
  }
  if (changed & DDS_LIVELINESS_CHANGED_STATUS) {
    dds_liveliness_changed_status_t s{};
    MITORI_DDS(dds_get_liveliness_changed_status(entity, &s));
    fn(LivelinessChangedEvent{s.alive_count, s.not_alive_count, s.alive_count_change, s.not_alive_count_change,
                              s.last_publication_handle});
  }
  if (changed & DDS_SAMPLE_LOST_STATUS) {
    dds_sample_lost_status_t s{};
    MITORI_DDS(dds_get_sample_lost_status(entity, &s));
    fn(SampleLostEvent{s.total_count, s.total_count_change});
  }
  if (changed & DDS_SAMPLE_REJECTED_STATUS) {
    dds_sample_rejected_status_t s{};
    MITORI_DDS(dds_get_sample_rejected_status(entity, &s));
    fn(SampleRejectedEvent{s.total_count, s.total_count_change, rejected_reason(s.last_reason)});
  }
  if (changed & DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS) {
    dds_requested_incompatible_qos_status_t s{};
    MITORI_DDS(dds_get_requested_incompatible_qos_status(entity, &s));
    fn(IncompatibleQosEvent{side, s.total_count, s.total_count_change,
                            policy_name(static_cast<dds_qos_policy_id_t>(s.last_policy_id))});
  }
}

std::string describe(const StatusEvent& event) {
  std::ostringstream os;
  auto side = [](Side s) { return s == Side::kWriter ? "writer" : "reader"; };
  std::visit(
      [&](const auto& e) {
        using E = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<E, MatchedEvent>) {
          os << side(e.side) << " matched: " << e.current << " now (" << e.current_change << "), " << e.total
             << " in total";
        } else if constexpr (std::is_same_v<E, DeadlineMissedEvent>) {
          os << side(e.side) << " deadline missed: " << e.total << " in total (+" << e.change << ")";
        } else if constexpr (std::is_same_v<E, LivelinessChangedEvent>) {
          os << "liveliness changed: " << e.alive << " alive (" << e.alive_change << "), " << e.not_alive
             << " not alive (" << e.not_alive_change << ")";
        } else if constexpr (std::is_same_v<E, LivelinessLostEvent>) {
          os << "liveliness lost: " << e.total << " in total (+" << e.change << ")";
        } else if constexpr (std::is_same_v<E, SampleLostEvent>) {
          os << "samples lost: " << e.total << " in total (+" << e.change << ")";
        } else if constexpr (std::is_same_v<E, SampleRejectedEvent>) {
          os << "samples rejected: " << e.total << " in total (+" << e.change << "), last by " << e.reason;
        } else if constexpr (std::is_same_v<E, IncompatibleQosEvent>) {
          os << side(e.side) << " incompatible QoS: policy " << e.policy << ", " << e.total << " in total";
        }
      },
      event);
  return os.str();
}

}  // namespace mitori::mesh

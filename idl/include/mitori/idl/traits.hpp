// Binds each idlc-generated C type to its topic descriptor, so mesh::Writer<T> and
// mesh::Reader<T> can be typed. One line per topic type; a type without a line here cannot
// be used with the typed API (a compile error, not a runtime surprise).
#pragma once

#include <algorithm>
#include <span>
#include <string_view>
#include <type_traits>

#include "mitori/idl/bench.h"
#include "mitori/idl/control.h"
#include "mitori/idl/perception.h"
#include "mitori/idl/playback.h"
#include "mitori/idl/sim.h"
#include "mitori/idl/sensing.h"
#include "mitori/idl/skill.h"
#include "mitori/idl/system.h"
#include "mitori/idl/task.h"

namespace mitori::idl {

template <class T>
struct TopicType;  // specialised below for every @topic type

#define MITORI_TOPIC_TYPE(c_type)                                               \
  template <>                                                                   \
  struct TopicType<c_type> {                                                    \
    static const dds_topic_descriptor_t& descriptor() { return c_type##_desc; } \
    static std::string_view type_name() { return c_type##_desc.m_typename; }    \
  }

MITORI_TOPIC_TYPE(mitori_sensing_DepthFrame);
MITORI_TOPIC_TYPE(mitori_perception_ObjectPose);
MITORI_TOPIC_TYPE(mitori_task_ContactState);
MITORI_TOPIC_TYPE(mitori_task_TaskModel);
MITORI_TOPIC_TYPE(mitori_skill_SubSkillCommand);
MITORI_TOPIC_TYPE(mitori_skill_SubSkillStatus);
MITORI_TOPIC_TYPE(mitori_skill_SkillPlan);
MITORI_TOPIC_TYPE(mitori_skill_PlanOutcome);
MITORI_TOPIC_TYPE(mitori_control_ArmSetpoint);
MITORI_TOPIC_TYPE(mitori_control_ArmState);
MITORI_TOPIC_TYPE(mitori_control_HandSetpoint);
MITORI_TOPIC_TYPE(mitori_control_HandState);
MITORI_TOPIC_TYPE(mitori_system_Health);
MITORI_TOPIC_TYPE(mitori_system_StreamStats);
MITORI_TOPIC_TYPE(mitori_bench_Payload);
MITORI_TOPIC_TYPE(mitori_playback_PlaybackControl);
MITORI_TOPIC_TYPE(mitori_playback_PlaybackAck);
MITORI_TOPIC_TYPE(mitori_sim_WorldTruth);
MITORI_TOPIC_TYPE(mitori_sim_DemonstrationEvent);
MITORI_TOPIC_TYPE(mitori_sim_HandContact);
MITORI_TOPIC_TYPE(mitori_sim_PegPlacement);

#undef MITORI_TOPIC_TYPE

template <class T>
concept TopicData = requires {
  TopicType<T>::descriptor();
};

// Every topic type of the data model, for tools and for the catalogue's consistency check.
inline constexpr const dds_topic_descriptor_t* kAllTopicDescriptors[] = {
    &mitori_sensing_DepthFrame_desc,     &mitori_perception_ObjectPose_desc,
    &mitori_task_ContactState_desc,      &mitori_task_TaskModel_desc,
    &mitori_skill_SubSkillCommand_desc,  &mitori_skill_SubSkillStatus_desc,
    &mitori_control_ArmSetpoint_desc,    &mitori_control_ArmState_desc,
    &mitori_control_HandSetpoint_desc,   &mitori_control_HandState_desc,
    &mitori_system_Health_desc,          &mitori_system_StreamStats_desc,
    &mitori_bench_Payload_desc,          &mitori_playback_PlaybackControl_desc,
    &mitori_playback_PlaybackAck_desc,   &mitori_sim_WorldTruth_desc,
    &mitori_sim_DemonstrationEvent_desc, &mitori_sim_HandContact_desc,
    &mitori_skill_SkillPlan_desc,        &mitori_skill_PlanOutcome_desc,
    &mitori_sim_PegPlacement_desc,
};

inline const dds_topic_descriptor_t* find_descriptor(std::string_view type_name) {
  for (const auto* d : kAllTopicDescriptors) {
    if (type_name == d->m_typename) return d;
  }
  return nullptr;
}

// A sequence that borrows caller memory for a write: nothing is copied and dds_write never
// frees it (_release = false). The span must outlive the write call.
template <class Seq, class Elem>
void borrow_sequence(Seq& seq, std::span<Elem> data) {
  seq._buffer = const_cast<std::remove_const_t<Elem>*>(data.data());
  seq._length = static_cast<uint32_t>(data.size());
  seq._maximum = static_cast<uint32_t>(data.size());
  seq._release = false;
}

// Copies text into a bounded IDL string (a char array), truncating to fit; returns false if
// it had to truncate.
template <size_t N>
bool copy_bounded(char (&dst)[N], std::string_view src) {
  const size_t n = std::min(src.size(), N - 1);
  src.copy(dst, n);
  dst[n] = '\0';
  return n == src.size();
}

}  // namespace mitori::idl

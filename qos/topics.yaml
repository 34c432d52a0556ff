# Every topic of the mesh: its DDS name, its IDL type and its QoS profile (qos/profiles.yaml).
# Services and tools ask for a topic by name; nothing else decides its QoS. Each topic's kind
# (stream: on a clock; state: on change; event: when something happens) tells the tools what
# counts as loss on it (libs/qos/include/mitori/qos/catalogue.hpp).
version: 1
topics:
  depth_frames:
    type: mitori::sensing::DepthFrame
    profile: sensor_stream
    kind: stream
    description: depth images from the depth camera service
  object_poses:
    type: mitori::perception::ObjectPose
    profile: state_stream
    kind: stream
    description: per-frame pose of each object, from perception
  contact_state:
    type: mitori::task::ContactState
    profile: latched_changes
    kind: state
    description: the contact relation when it changes, from task recognition
  task_model:
    type: mitori::task::TaskModel
    profile: latched_state
    kind: state
    description: the learned task at the end of a demonstration
  skill_plan:
    type: mitori::skill::SkillPlan
    profile: latched_state
    kind: state
    description: the whole plan of a task, from the planner, before it sends the first command
  skill_command:
    type: mitori::skill::SubSkillCommand
    profile: command_event
    kind: event
    description: sub-skill commands from the planner to the skill executor
  skill_status:
    type: mitori::skill::SubSkillStatus
    profile: command_event
    kind: event
    description: sub-skill status from the skill executor
  plan_outcome:
    type: mitori::skill::PlanOutcome
    profile: latched_state
    kind: state
    description: how the plan of a task ended (all succeeded, which step failed and why), from the planner
  arm_setpoint:
    type: mitori::control::ArmSetpoint
    profile: control_command
    kind: stream
    description: setpoints for the arm service; one commander at a time
  arm_state:
    type: mitori::control::ArmState
    profile: control_stream
    kind: stream
    description: joint and TCP state of the arm, every cycle
  hand_setpoint:
    type: mitori::control::HandSetpoint
    profile: control_command
    kind: stream
    description: setpoints for the hand service; one commander at a time
  hand_state:
    type: mitori::control::HandState
    profile: control_stream
    kind: stream
    description: finger state and fingertip wrenches, every cycle
  health:
    type: mitori::system::Health
    profile: health
    kind: stream
    description: heartbeat and state of every service
  bench_ping:
    type: mitori::bench::Payload
    profile: bench_roundtrip
    kind: stream
    description: round-trip benchmark, ping direction
  bench_pong:
    type: mitori::bench::Payload
    profile: bench_roundtrip
    kind: stream
    description: round-trip benchmark, pong direction
  bench_stream:
    type: mitori::bench::Payload
    profile: bench_throughput
    kind: stream
    description: throughput benchmark
  stream_stats:
    type: mitori::system::StreamStats
    profile: state_stream
    kind: stream
    description: rate, loss and latency of a stream as one service receives it
  world_truth:
    type: mitori::sim::WorldTruth
    profile: state_stream
    kind: stream
    description: simulation only; the true poses for the simulated sensors and for scoring
  hand_contact:
    type: mitori::sim::HandContact
    profile: control_stream
    kind: stream
    description: simulation only; what the simulated fingertip sensors feel, from the world's physics
  peg_placement:
    type: mitori::sim::PegPlacement
    profile: latched_state
    kind: state
    description: simulation only; where the robot cell's peg stands against the hole, and where it ended
  demonstration_events:
    type: mitori::sim::DemonstrationEvent
    profile: command_event
    kind: event
    description: a demonstration started or ended (what an operator would say)
  play_control:
    type: mitori::playback::PlaybackControl
    profile: command_event
    kind: event
    description: pause, resume, step and stop commands for mitori play
  play_ack:
    type: mitori::playback::PlaybackAck
    profile: state_stream
    kind: event
    description: samples processed per subscriber, for mitori play --lockstep

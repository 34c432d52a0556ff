# mitori QoS profiles: one per topic class of ARCHITECTURE.md.
#
# Code never sets a policy; it names a topic, and qos/topics.yaml gives the topic its profile.
# A deployment layers its own file on top (`--qos-overrides FILE`, same format): it may change
# any field of a profile here or add profiles. Unset policies take the DDS defaults.
#
# Format, per profile:
#   base: other_profile              inherit everything from another profile first
#   <policy>: ...                     applies to writers and readers
#   writer: {<policy>: ...}           writer-only values (lifespan, ownership_strength, ...)
#   reader: {<policy>: ...}           reader-only values
# Durations: 10ms, 1.5s, 250us, 0, infinite.  Counts: a positive integer or unlimited.
#
# Request/offered rules to keep in mind: a writer must offer at least what a reader asks for
# (reliability, durability, liveliness), and at most the reader's deadline, lease and
# latency budget. tests/unit/catalogue_test.cpp checks every topic's pair.
#
# The control-path values assume the arm's 2 ms cycle (PA10, 500 Hz); T below is that period.

version: 1
profiles:

  # Depth frames: 15-30 fps, 110 KB (280x200) to 600 KB (640x480) each.
  sensor_stream:
    description: newest frame wins, never blocks the camera
    # A lost fragment of a 600 KB reliable sample costs a ~100 ms repair round (heartbeat and
    # NACK delay) and makes the writer block above WhcHigh (500 kB, less than one frame); by
    # then the next frame is already there. Best effort drops a late frame instead.
    reliability: best_effort
    # Only the newest frame matters; one slot per camera bounds memory at one frame.
    history: {kind: keep_last, depth: 1}
    # A late joiner wants the next frame, not an old one.
    durability: volatile
    # Frame age is checked by the application (stamp vs now); a DDS deadline would also
    # disable the shared-memory path, which requires an infinite deadline.
    deadline: infinite
    # 0 keeps dds_write synchronous: the frame leaves in the camera's own thread.
    latency_budget: 0
    # Infinite: shared memory needs automatic liveliness with no lease, and a dead camera
    # shows on the health topic anyway.
    liveliness: {kind: automatic, lease_duration: infinite}

  # Object poses and per-frame contact relations: small, 15-30 Hz, keyed per object.
  state_stream:
    description: every sample wanted, bounded memory
    # Recognition uses every frame's pose (the transition filter looks at sequences).
    # 50 ms: perception must not stall behind a slow reader for longer than about a frame.
    reliability: {kind: reliable, max_blocking_time: 50ms}
    # Two seconds of history at 30 Hz per object bounds memory while a slow reader catches up;
    # beyond that the oldest goes (a stalled consumer must not stall perception).
    history: {kind: keep_last, depth: 64}
    # Poses are per frame: a late joiner starts with the next frame.
    durability: volatile
    # 0: synchronous writes, no extra sendq hop (see control_stream).
    latency_budget: 0
    # 1 s: a crashed perception service is noticed within a second by task recognition.
    liveliness: {kind: automatic, lease_duration: 1s}

  # Task model, current plan, service descriptions: written rarely, read by late joiners.
  latched_state:
    description: late joiners get the last value
    # The last value must arrive; 1 s of blocking is harmless for something written rarely.
    reliability: {kind: reliable, max_blocking_time: 1s}
    # Only the newest value per instance matters (a new task model replaces the old one).
    history: {kind: keep_last, depth: 1}
    # Kept by the writer for readers that join later (a planner started after recognition).
    durability: transient_local
    # Cyclone serves late joiners from the durability service history, not the writer's
    # history (it defaults to keep_last 1; stated here so it is not a surprise).
    durability_service:
      history: {kind: keep_last, depth: 1}
    # 0: synchronous writes (see control_stream).
    latency_budget: 0

  # The contact state: written when it changes, at times two at once (an implied state and the
  # one seen), read live by recorders and task-level tools, and late by a tool started after a
  # change (`mitori echo contact_state` shows the current state, not nothing).
  latched_changes:
    description: every change delivered, a late joiner gets the current one
    # As state_stream: perception's pace, never stalled long behind a slow reader.
    reliability: {kind: reliable, max_blocking_time: 50ms}
    # Two changes written back to back both reach a live reader: depth 1 could replace the
    # first before it was delivered.
    history: {kind: keep_last, depth: 64}
    durability: transient_local
    # What a late joiner gets (Cyclone serves it from here, not from the history above): the
    # current state only.
    durability_service:
      history: {kind: keep_last, depth: 1}
    latency_budget: 0
    liveliness: {kind: automatic, lease_duration: 1s}

  # Sub-skill commands and statuses: events, none may be lost.
  command_event:
    description: reliable, none lost, ordered by the writer
    # max_blocking_time 1 s: a full reader makes the planner wait rather than drop a command.
    reliability: {kind: reliable, max_blocking_time: 1s}
    # keep_all: nothing is overwritten. The cap bounds the reader's memory (Cyclone applies
    # resource limits in the reader history only); a writer whose reader is full or gone keeps
    # its unacknowledged samples up to the WhcHigh watermark (500 kB), then dds_write blocks up
    # to max_blocking_time and fails with a timeout the planner reports.
    history: keep_all
    resource_limits: {max_samples: 256, max_instances: unlimited, max_samples_per_instance: 256}
    # Volatile: a restarted executor must not replay old commands (the same reason ROS 2
    # services are volatile).
    durability: volatile
    # Statuses and commands carry the planner's time; readers order by it.
    destination_order: by_source_timestamp
    # 0: synchronous writes (see control_stream).
    latency_budget: 0
    # 1 s: the planner learns within a second that the executor is gone.
    liveliness: {kind: automatic, lease_duration: 1s}
    writer:
      # A command not taken within 2 s is stale: the executor's view of the world moved on.
      lifespan: 2s

  # Arm and hand setpoints and states: 500 Hz - 1 kHz, small, the real-time path.
  control_stream:
    description: newest only; stale is worse than none; deadline and liveliness watched
    # A retransmitted setpoint arrives after its successor would have; the next sample
    # comes within one period T anyway.
    reliability: best_effort
    # One slot: only the newest setpoint or state is ever used.
    history: {kind: keep_last, depth: 1}
    # A restarted arm must not act on a setpoint from before its restart.
    durability: volatile
    # Monitors only (the arm service owns the safety watchdog): readers complain after 3 T
    # without a sample, writers promise 2 T.
    deadline: 6ms
    # Must stay 0: a non-zero budget switches Cyclone to asynchronous writes through the
    # sendq thread, an extra hop on the control path.
    latency_budget: 0
    # Liveliness is asserted by the writes themselves: a stalled loop, not only a dead
    # process, makes the writer not-alive after 10 T.
    liveliness: {kind: manual_by_topic, lease_duration: 20ms}
    # Readers keep the newest by the writer's clock, so a reordered packet cannot roll back.
    destination_order: by_source_timestamp
    writer:
      deadline: 4ms
      # In Cyclone, transport_priority >= SynchronousDeliveryPriorityThreshold (set to 1 in
      # the control domain's config) keeps delivery on the receive thread instead of the
      # shared delivery queue behind large samples. It sets no DSCP.
      transport_priority: 1
      # Expires a setpoint 2 T after reception; the arm also checks the source timestamp.
      lifespan: 4ms

  # Setpoints: as control_stream, but only one commander owns the arm at a time.
  control_command:
    base: control_stream
    description: control stream with exclusive ownership of the arm or hand
    # The strongest alive writer wins; a second commander with lower strength is ignored,
    # one with higher strength takes over. Strength is per writer (a deployment override
    # gives the executor and a teleoperation tool their values).
    ownership: exclusive
    writer:
      ownership_strength: 10

  # Service heartbeats: who is alive on which host.
  health:
    description: latched heartbeat per service, liveliness with a short lease
    # State changes (RUNNING -> STOPPING) must arrive; 100 ms of blocking at most, so a
    # stuck tool cannot hold up a service's main loop.
    reliability: {kind: reliable, max_blocking_time: 100ms}
    # The newest state per service is all that matters.
    history: {kind: keep_last, depth: 1}
    # A tool started later sees every service's last state at once.
    durability: transient_local
    durability_service:
      history: {kind: keep_last, depth: 1}
    # 0: synchronous writes (see control_stream).
    latency_budget: 0
    # Automatic liveliness is kept by the participant, so it proves the process is alive;
    # 1 s: a kill -9'd service is reported within a second, while a loaded 2-core machine
    # does not see false alarms (leases shorter than ~200 ms did).
    liveliness: {kind: automatic, lease_duration: 1s}
    # Services publish every 250 ms; 1 s without one is worth a warning.
    deadline: 1s
    writer:
      # Dispose on unregister is off: a service that stops keeps its last state (STOPPING)
      # visible, and liveliness says it is gone.
      autodispose_unregistered_instances: false

  # For benchmarks: as close as possible to ddsperf's defaults (reliable, keep last 1 for
  # ping/pong), so the comparison measures the layer, not the QoS.
  bench_roundtrip:
    reliability: {kind: reliable, max_blocking_time: 1s}
    history: {kind: keep_last, depth: 1}
    durability: volatile
    latency_budget: 0

  # ddsperf pub/sub: reliable, keep-all, the writer blocks when readers fall behind.
  bench_throughput:
    reliability: {kind: reliable, max_blocking_time: 10s}
    history: keep_all
    durability: volatile
    latency_budget: 0

# mitori-arm configuration: every field, with its default.
arm_id: 0                 # key of arm_setpoint / arm_state (0 for a single arm)
driver: simulated         # the only driver built: an ideal position servo (the world simulates contact)
tool_length_m: 0.15       # flange to the hand's grasp centre, along the flange's z axis
period_ms: 2.0            # the loop's cycle: 2 ms as the PA10; 1 ms for a 1 kHz loop (0.5 to 20)
hold_after_cycles: 3      # hold after this many cycles without a valid setpoint
max_age_cycles: 2         # reject setpoints stamped more than this many cycles ago
start_posture: tcp        # preferred: the model's posture; tcp: the tool centre point above the environment object, pointing down
start_height_m: 0.2       # with tcp: this high above the environment object's origin, metres
cell: cell.yaml           # the cell geometry (arm base, environment object), shared; relative to this file

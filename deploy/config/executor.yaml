# mitori-executor configuration: every field, with its default.
arm_id: 0                 # the arm it commands (arm_setpoint / arm_state key)
hand_id: 0                # the hand whose fingertips it reads (0 right, 1 left)
period_ms: 2.0            # its loop: the arm's cycle
cell: cell.yaml           # where the arm's base stands and the environment object (the task frame) is believed to be: the shared cell geometry, relative to this file
grasp_depth_m: 0.055      # the grasped object's origin beyond the grasp centre, along the palm axis
arm_lost_after_ms: 60.0   # a running sub-skill fails after this long without arm_state (3 leases of 20 ms)
first_arm_state_ms: 5000  # a command that comes before any arm_state waits this long for one
max_force_n: 60.0         # a sub-skill fails above this contact force

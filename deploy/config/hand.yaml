# mitori-hand configuration: every field, with its default.
hand_id: 0                # 0: the right hand (4 fingers), 1: the left (3 fingers)
driver: simulated         # fingers follow the command; fingertips feel the world's hand_contact
period_ms: 2.0            # the loop's cycle (0.5 to 20)
hold_after_cycles: 3      # hold (keep the fingers and the grasp force) after this many cycles without a valid setpoint
max_age_cycles: 2         # reject setpoints stamped more than this many cycles ago

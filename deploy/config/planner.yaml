# mitori-planner configuration: every field, with its default.
# task_id: peg_in_hole        # the task model to plan; default: the first that comes
press_force_n: 5.0           # pushed back against a detaching direction (5.2)
drop_press_force_n: 2.0      # lighter, sliding over the hole's mouth to drop in (its friction tips the peg)
speed_m_s: 0.01              # along a sub-skill's direction, on position-controlled axes
turn_speed_rad_s: 0.1        # about a rotation sub-skill's axis
end_torque_fraction: 0.5     # a make-contact in rotation ends at this share of press x the face's lever
end_force_n: 4.0             # a make-contact ends at this counter-force (5.5)
end_drag_fraction: 0.4       # a slide ends when the normal drag falls below this share of the press (5.6)
timeout_s: 20.0              # of every sub-skill
min_move_m: 0.001            # a transition without a sub-skill is a demonstrated move when it moved this far
approach_m: 0.015            # the start: this far short of the first contact
approach_speed_m_s: 0.03     # the free move from wherever the robot holds the object to the start
approach_timeout_s: 30.0
status_grace_s: 5.0          # past a sub-skill's timeout by this much without its final status: the executor is gone

# mitori-task-recognition configuration: every field, with its default.
grasped_object: peg            # object ids on object_poses (models: <parts>/peg.off, block.off)
environment_object: holed_block
parts: square_peg             # the part pair: models/<pair>/ or a folder (a deployment's parts: wins)
contact_tolerance_m: 0.001     # features this close at the measured poses are in contact
min_frames: 3                  # frames of the last `window` a new contact state must show (flicker)
window: 5
override_frames: 4             # ... of the last `override_window` for an impossible direct
override_window: 8             # transition, taken through the implied state between (0: never)
excursion_frames: 8            # the task model leaves out states that return to the one before within this many frames (0: keep all)
task_id: peg_in_hole           # key of the task model
end_after_idle_s: 3.0          # no poses for this long after a demonstration: it ended (0: off)

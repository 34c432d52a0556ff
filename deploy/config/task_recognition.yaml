# mitori-task-recognition configuration: every field, with its default.
grasped_object: peg            # <models_dir>/<name>.off
environment_object: holed_block
# models_dir: /path/to/models   # default: the installed or source tree's models/
contact_tolerance_m: 0.003     # features this close at the measured poses are in contact
min_frames: 3                  # frames a new contact state must last (flicker)
override_frames: 10            # ... before an impossible direct transition is taken (0: never)
task_id: peg_in_hole           # key of the task model
end_after_idle_s: 3.0          # no poses for this long after a demonstration: it ended (0: off)

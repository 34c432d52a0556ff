# The robot cell's geometry, shared by every service that places its parts: the demonstration
# world and the simulated robot cell put the environment object (the holed block) there, the
# executor believes it there and the arm starts above it (their configs' `cell:` name this
# file; `mitori deploy check` fails a deployment whose services read different ones).
arm_base_m: [-0.55, 0.0, 0.0]  # the arm base's origin in the world, metres (its axes are the world's)
environment:                   # the environment object, the task frame
  position_m: [0.0, 0.0, 0.0]  # its origin on the table (z = 0), metres
  yaw_rad: 0.0                 # about the world's z axis

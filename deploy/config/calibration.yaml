# The depth camera's calibration, shared by every service that reads it: the depth camera
# renders from it, perception back-projects with it (their configs' `calibration:` name this
# file; `mitori deploy check` fails a deployment whose services read different ones).
# These values are the thesis cell's simulated camera: a lab puts its own measured camera here.
intrinsics:                  # pixels; the thesis sensor's 280 x 200 mode, 0.7 rad across
  width: 280
  height: 200
  fx: 383.531702             # focal lengths
  fy: 383.531702
  cx: 139.5                  # principal point (pixel centres at integers: the centre is (w - 1) / 2)
  cy: 99.5
world_T_camera:              # the optical frame (x right, y down the image, z along the view) in the world
  # Above, in front of and to the side of the holed block, 0.70 m from it, in the middle of the
  # sensor's 0.51-1.01 m range, looking at (0, 0, 0.04): from a corner it sees three faces of
  # each box-shaped part, so no motion along a face is left unconstrained for the matcher.
  position_m: [0.22, -0.36, 0.60]
  orientation_xyzw: [-0.912892737, -0.256856738, 0.085928454, 0.305397719]   # unit quaternion

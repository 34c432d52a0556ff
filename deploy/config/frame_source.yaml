# mitori-frame-source configuration: every field, with its default.
camera_id: camera0              # key of the frames on depth_frames (several cameras may share it)
frame_id: camera0_optical       # coordinate frame of the depth image
rate_hz: 15                     # thesis sensor: 15 fps (up to 30)
width: 280                      # thesis sensor: 280 x 200 (up to 1280 x 960)
height: 200
horizontal_fov_rad: 0.8
min_valid_m: 0.510              # thesis sensor valid range 510-1010 mm; outside is written as 0
max_valid_m: 1.010

# mitori-depth-camera configuration: every field, with its default.
camera_id: camera0             # key of the frames on depth_frames
frame_id: camera0_optical
# models_dir: /path/to/models   # default: the installed or source tree's models/
rate_hz: 15                    # thesis sensor: 15 fps (up to 30)
width: 280                     # thesis sensor: 280 x 200 (up to 640 x 480)
height: 200
horizontal_fov_rad: 0.7
eye_x: 0.22                    # the camera's centre, world (m): above a corner of the cell
eye_y: -0.36
eye_z: 0.60
target_x: 0.0                  # the point it looks at
target_y: 0.0
target_z: 0.04
sigma_at_1m_m: 0.0015          # stereo depth noise at 1 m (grows with z^2; README.md)
min_valid_m: 0.510             # thesis sensor valid range; outside is written as 0
max_valid_m: 1.010
seed: 1                        # of the noise

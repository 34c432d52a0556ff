# mitori-depth-camera configuration: every field, with its default.
source: render                 # render: simulate world_truth; folder: play recorded images
# With source: folder (services/depth_camera/README.md: the folder, the intrinsics file). Relative
# paths are relative to the working directory. rate_hz is the playback rate; camera_id,
# frame_id, min_valid_m and max_valid_m label the frames; the other keys are for rendering
# (a played frame carries its intrinsics file's intrinsics, not the calibration's).
# folder: /path/to/recording   # required with source: folder: the *.png depth images, by name
# intrinsics_file: /path/to/recording/intrinsics.yaml   # default: <folder>/intrinsics.yaml
# loop: false                  # after the last image: start again (true) or stop publishing
# depth_unit_m: 0.001          # metres per count of the 16-bit images (frames are published in mm)
camera_id: camera0             # key of the frames on depth_frames
world_id: sim                  # the world_truth instance rendered (the demonstration world); empty: any
frame_id: camera0_optical
parts: square_peg             # the part pair: models/<pair>/ or a folder (a deployment's parts: wins)
rate_hz: 15                    # thesis sensor: 15 fps (up to 30)
calibration: calibration.yaml  # what it renders with: the intrinsics and pose, shared with perception.yaml; relative to this file
sigma_at_1m_m: 0.0015          # stereo depth noise at 1 m (grows with z^2; README.md)
min_valid_m: 0.510             # thesis sensor valid range; outside is written as 0
max_valid_m: 1.010
seed: 1                        # of the noise

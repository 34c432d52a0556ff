# mitori-perception configuration: every field, with its default.
camera_id: camera0             # frames of other cameras are ignored
grasped_object: peg            # <models_dir>/<name>.off
environment_object: holed_block
# models_dir: /path/to/models   # default: the installed or source tree's models/
eye_x: 0.22                    # the camera's calibration: as in depth_camera.yaml
eye_y: -0.36
eye_z: 0.60
target_x: 0.0
target_y: 0.0
target_z: 0.04
background_frames: 10          # the first frames, of the empty table, are the background
point_stride: 0                # every n-th pixel in u and v becomes a point (0: ~140 columns)

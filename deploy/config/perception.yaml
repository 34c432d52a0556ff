# mitori-perception configuration: every field, with its default.
camera_id: camera0             # frames of other cameras are ignored
grasped_object: peg            # object ids on object_poses (models: <parts>/peg.off, block.off)
environment_object: holed_block
parts: square_peg             # the part pair: models/<pair>/ or a folder (a deployment's parts: wins)
eye_x: 0.22                    # the camera's calibration: as in depth_camera.yaml
eye_y: -0.36
eye_z: 0.60
target_x: 0.0
target_y: 0.0
target_z: 0.04
background_frames: 10          # the first frames, of the empty table, are the background
point_stride: 0                # every n-th pixel in u and v becomes a point (0: ~140 columns)

# mitori-perception configuration: every field, with its default.
camera_id: camera0             # frames of other cameras are ignored
grasped_object: peg            # object ids on object_poses (models: <parts>/peg.off, block.off)
environment_object: holed_block
parts: square_peg             # the part pair: models/<pair>/ or a folder (a deployment's parts: wins)
calibration: calibration.yaml  # the camera's pose (and intrinsics), shared with depth_camera.yaml; relative to this file
background_frames: 10          # the first frames, of the empty table, are the background
point_stride: 0                # every n-th pixel in u and v becomes a point (0: ~140 columns)
threads: 0                     # a frame that has to search uses this many cores (0: one per core it may run on, at most 4; the poses do not depend on it)

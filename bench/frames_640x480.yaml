# mitori-frame-source for control_path_vs_ddsperf.sh: the largest frames the control path must
# live beside, 640x480 uint16 depth (600 KiB) at 30 fps.
camera_id: bench_camera
frame_id: bench_camera_optical
rate_hz: 30
width: 640
height: 480

# mitori-frame-monitor configuration: every field, with its default.
topic: depth_frames             # the DepthFrame topic to measure
window_s: 2.0                   # figures cover the last window_s seconds
report_period_s: 1.0            # how often stream_stats is published and logged

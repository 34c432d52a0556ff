# mitori-world configuration: every field, with its default.
world_id: sim                  # key of world_truth
parts: square_peg             # the part pair: models/<pair>/ or a folder (a deployment's parts: wins)
seed: 1                        # of the demonstration (start pose, timing, tremor)
way: aligned                   # how the person puts the peg in: aligned, blind or tilted
rate_hz: 60                    # truth samples per second
wait_for_observers_s: 10       # the timeline starts once depth_frames has a writer and a reader, object_poses a writer (perception) and demonstration_events a reader (0: at once)
empty_scene_s: 1.0             # the empty table first (perception learns its background)
lead_in_s: 2.5                 # then the holed block alone (perception learns what stays)
time_scale: 1.0                # 2: the demonstration plays twice as fast
show_hand: true                # false: no occluding fingers (to measure what they cost)
cell: cell.yaml                # the holed block stands at the environment object of the shared cell geometry (relative to this file)
tremor_peak_m: 0.0002          # the demonstrator's tremor (peak, per axis)
timing_variation: 0.15         # each move's duration x U[1 - v, 1 + v]

# mitori-sim-cell (the simulated robot cell of the execution): every field, with its default.
world_id: cell                 # key of world_truth (the demonstration world is "sim")
parts: square_peg             # the part pair: models/<pair>/ or a folder (a deployment's parts: wins)
arm_id: 0                      # the arm whose arm_state moves the hand
hand_id: 0                     # the hand whose fingertips feel the peg (hand_contact)
cell: cell.yaml                # the arm's base and where the block is believed to be: the shared cell geometry, relative to this file
seed: 1                        # of this run's initial errors (the main job draws a fresh one)
hole_error_m: 0.002            # the block truly stands up to this far from where it is believed
grasp_offset_error_m: 0.002    # the peg sits up to this far from its nominal place in the fingers
grasp_angle_error_deg: 2.0     # ... and turned up to this much
grasp_depth_m: 0.055           # the peg's bottom beyond the grasp centre (as executor.yaml)
rate_hz: 60                    # world_truth samples per second

# Written by benchmarks/calibrate_replay.py (docs/replay.md, "Calibration"): lead 4 knots, cone fraction 0.7, fingertip radius 1 mm, stiffness floating 15 N/m, iiwa 60 N/m; as planned / pivoted of 8: floating 3/7 (drive 0.099 N), iiwa 1/1 (drive 2.510 N); then lead 4 knots, cone fraction 0.7, fingertip radius 1 mm, stiffness panda 15 N/m, panda damping 5, panda inner_damping 10; as planned / pivoted of 8: panda 2/2 (drive 1.983 N) (the shared constants kept)
# This level: 0.5 x the calibrated stiffness. Edit the calibration, not this file.
description: 'soft impedance (0.5 x calibrated: floating 7.5 N/m, iiwa 30 N/m, panda 7.5 N/m), drive lead 4 knots'
fingertip_radius: 0.001
schedule: {lead_knots: 4.0, cone_fraction: 0.7}
floating: {stiffness: 7.5}
iiwa: {stiffness_along: 30.0, stiffness_across: 30.0}
panda: {damping: 5.0, inner_damping: 10.0, stiffness_along: 7.5, stiffness_across: 7.5}

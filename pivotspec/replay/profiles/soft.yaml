# The study's low stiffness level: half the reference impedance, everything else the reference's.
description: soft impedance (15 N/m) for the stiffness study
floating: {stiffness: 15.0}
iiwa: {stiffness_along: 15.0, stiffness_across: 15.0}

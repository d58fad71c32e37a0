# The study's high stiffness level: twice the reference impedance, more damping for the arm.
description: stiff impedance (60 N/m) for the stiffness study
floating: {stiffness: 60.0}
iiwa: {stiffness_along: 60.0, stiffness_across: 60.0, damping: 15.0}

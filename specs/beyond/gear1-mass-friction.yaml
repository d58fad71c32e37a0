# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Gear 1, mass and wall-friction error together (docs/joint-uncertainty.md): the largest box
# eps in [-k s, k s] x delta_A in [-s, s], k = |mg| / mu_A = 4.58 N by default.
pivotspec: 1
extends: ../base/gear1.yaml
name: gear1-mass-friction
description: gear1, joint mass + wall-friction box held at its vertices (pivotspec's own extension)
robustness: {uncertainty: [mass, friction]}

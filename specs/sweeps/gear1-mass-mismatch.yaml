# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Gear 1 planned with a believed mass of 100 to 170 g (the true part is 140 g), both as the
# benchmark TO and as the mass-robust bilevel plan: 8 runs.
pivotspec: 1
extends: ../base/gear1.yaml
name: gear1-mass-mismatch
robustness: {uncertainty: mass}
sweep:
  object.mass: [100 g, 110 g, 140 g, 170 g]
  robustness.uncertainty: [none, mass]

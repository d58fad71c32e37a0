# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Peg 1 planned with a believed mass of 32 to 55 g (the true part is 45 g): gear 1's 100, 110,
# 140 and 170 g of Table IV in the same ratios to the true mass, rounded to whole grams. Both as
# the benchmark TO and as the mass-robust bilevel plan: 8 runs.
pivotspec: 1
extends: ../base/peg1.yaml
name: peg1-mass-mismatch
robustness: {uncertainty: mass}
sweep:
  object.mass: [32 g, 35 g, 45 g, 55 g]
  robustness.uncertainty: [none, mass]

pivotspec: 1
extends: ../../../specs/peg1-benchmark.yaml
name: sweep-too-many
# three ranges of 1000 values: 10^9 variants, which validate expanded one by one
sweep:
  object.mass: {start: 100 g, stop: 200 g, num: 1000}
  contacts.wall.mu: {start: 0.1, stop: 0.5, num: 1000}
  contacts.floor.mu: {start: 0.1, stop: 0.5, num: 1000}

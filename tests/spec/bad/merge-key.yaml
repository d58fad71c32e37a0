pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: merge-key
base: &base {horizon: 60}
task:
  <<: *base

extends: ../../../specs/base/gear1.yaml
name: missing-version

pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: multi
---
pivotspec: 1

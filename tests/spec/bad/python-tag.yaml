pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: python-tag
description: !!python/object/apply:os.system ["true"]

pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: timestamp-invalid
# YAML 1.1 reads 2001-13-45 as a date, which has no month 13
description: 2001-13-45

# The reference replay controller (docs/replay.md): every value is the ReplayProfile default.
description: reference controller, middle stiffness (floating finger and iiwa 30 N/m)

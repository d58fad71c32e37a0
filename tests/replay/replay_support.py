"""What the replay tests share beside the fixtures of conftest.py."""

#: the fields of a trial record that a seeded trial reproduces exactly (not wall time, frames or files)
STABLE = (
    "pivoted",
    "as_planned",
    "misses",
    "reason",
    "time_of_failure",
    "theta_max_deg",
    "time_to_goal",
    "settled_at",
    "events",
    "finger_force",
    "timeline",
    "drive",
    "contact_forces",
    "p_y",
    "true_params",
    "sim_time",
)

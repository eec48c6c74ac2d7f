# px4: the coquad graph for real vehicles through the PX4 bridges (src/coquad_px4/README.md,
# bring-up; docs/interfaces.md): no sim, the estimator on the bridges' odometry, stepped at
# the control rate on the system clock (the PX4 stamps must be on it: UXRCE_DDS_SYNCT 1).
#   python scripts/coquad_launch.py --profile px4
description: >-
  Real vehicles through the PX4 bridges (src/coquad_px4/README.md): no sim, wall-clock mode,
  --sensing odometry, the estimator stepped by its timer on the system clock.
options:
  mode: realtime
  sensing: odometry
  without: [sim]
set:
  estimator:step_source: timer
  "**:use_sim_time": false

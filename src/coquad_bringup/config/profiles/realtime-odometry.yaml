# realtime-odometry: the estimator in the loop in real time (src/coquad_estimation/README.md,
# "real time, 250 Hz"): with --fifo the chain of four processes gets every CPU, 1 to 14 % of
# the agents' commands late on 2 cores, rotors saturated 0.1 %. SCHED_FIFO needs CAP_SYS_NICE.
#   python scripts/coquad_launch.py --profile realtime-odometry --duration 30
description: >-
  Real time with the estimator on the agents' odometry (src/coquad_estimation/README.md):
  wall-clock mode at the default 250 Hz, --sensing odometry, the chain on SCHED_FIFO 50.
options:
  mode: realtime
  sensing: odometry
  fifo: 50

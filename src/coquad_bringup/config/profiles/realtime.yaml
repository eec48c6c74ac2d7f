# realtime: the real-time set-up of docs/performance.md ("Real time": 500 Hz; its numbers,
# and what the host must lose at most for them). SCHED_FIFO needs CAP_SYS_NICE and the CPU
# latency request root: the launcher refuses it where it may not.
#   python scripts/coquad_launch.py --profile realtime --duration 60
description: >-
  The real-time set-up (docs/performance.md, "Real time"): wall-clock mode at 500 Hz, the
  chain on SCHED_FIFO 50 on the first CPU, idle CPUs polling (a CPU latency request of 0 us).
options:
  mode: realtime
  fifo: 50
  cpu_latency: 0
set:
  "**:control_rate_hz": 500.0

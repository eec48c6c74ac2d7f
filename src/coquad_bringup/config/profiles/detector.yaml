# detector: the allocator's residual fault detector on (docs/faults.md; off by default: a
# plant unlike the vehicle the nodes believe can trip it). campaigns/faults.yaml flies with it.
#   python scripts/coquad_launch.py --profile detector --vehicle square4 \
#     --set 'sim:faults=["at 30 s: agent 1 rotor 1 stops"]' --duration 45
description: >-
  The residual fault detector on in the allocator (docs/faults.md): an unannounced rotor
  failure is isolated from the wrench residual and allocated around.
set:
  allocator:faults.detect: true

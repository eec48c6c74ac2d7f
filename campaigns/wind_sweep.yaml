# The wind targets of docs/robustness.md, every direction: the set-point and the circle in a
# 5 m/s wind from 8 directions with moderate Dryden turbulence, two Dryden seeds, flown by TLQR + integral with
# the profile of docs/robustness.md (--profile wind). 32 in-process flights, about 5 minutes on
# 2 cores:
#   python scripts/coquad_campaign.py campaigns/wind_sweep.yaml --out runs/campaigns/wind_sweep
name: wind_sweep
base:
  controller: tlqr
  profile: wind        # the launcher's profile (src/coquad_bringup/config/profiles/wind.yaml)
  set:
    sim:wind.turbulence: moderate
factors:
  scenario: [setpoint, circle]
  "sim:seed": [0, 1]
  wind:
    - {name: "from 000", set: {"sim:wind.velocity_ned_m_s": [-5.0000, 0.0000, 0.0]}}
    - {name: "from 045", set: {"sim:wind.velocity_ned_m_s": [-3.5355, -3.5355, 0.0]}}
    - {name: "from 090", set: {"sim:wind.velocity_ned_m_s": [-0.0000, -5.0000, 0.0]}}
    - {name: "from 135", set: {"sim:wind.velocity_ned_m_s": [3.5355, -3.5355, 0.0]}}
    - {name: "from 180", set: {"sim:wind.velocity_ned_m_s": [5.0000, -0.0000, 0.0]}}
    - {name: "from 225", set: {"sim:wind.velocity_ned_m_s": [3.5355, 3.5355, 0.0]}}
    - {name: "from 270", set: {"sim:wind.velocity_ned_m_s": [0.0000, 5.0000, 0.0]}}
    - {name: "from 315", set: {"sim:wind.velocity_ned_m_s": [-3.5355, 3.5355, 0.0]}}
design: grid
repeat: 1
seed: 0
figures: false
record: false

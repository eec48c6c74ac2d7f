# Integral action against wind: TLQR, TLQR + integral (LQI), PD, PD + integral (PID) side
# by side on the set-point mission, in calm air, a steady 5 m/s wind from the north, the same wind with moderate Dryden
# turbulence, a 5 m/s 1-cosine crosswind gust while holding, and a plant that is not the
# vehicle the nodes believe (payload 20 % heavier, its CG 0.2 m along the beam, motors 20 ms).
# The Dryden seed is fixed (sim:seed), so every controller meets the same air.
# The integral forms also fly the stiffer position loop they are tuned with: the profile `wind`
# (--profile wind, docs/robustness.md).
#   python scripts/coquad_campaign.py campaigns/wind.yaml --out runs/campaigns/wind
name: wind
base:
  scenario: setpoint
  duration_s: 45
  set:
    sim:seed: 1
factors:
  controller: [tlqr, pd]
  form:
    - {name: paper, set: {}}
    - name: integral
      # the launcher's profile (src/coquad_bringup/config/profiles/wind.yaml), and PD's
      # integral gains for PD + I
      profile: wind
      set:
        controller:pd.ki: [3.0, 10.0, 0.7, 5.0]
  condition:
    - {name: calm, set: {}}
    - {name: steady wind, set: {"sim:wind.velocity_ned_m_s": [-5.0, 0.0, 0.0]}}
    - name: wind + turbulence
      set: {"sim:wind.velocity_ned_m_s": [-5.0, 0.0, 0.0], "sim:wind.turbulence": moderate}
    - name: gust
      set: {"sim:wind.gust_amplitude_ned_m_s": [0.0, 5.0, 0.0], "sim:wind.gust_start_s": 30.0,
            "sim:wind.gust_duration_s": 2.0}
    - name: mismatch
      set: {"sim:truth.payload_mass_scale": 1.2, "sim:truth.payload_cg_shift_m": [0.2, 0.0, 0.0],
            "sim:truth.motor_time_constant_s": 0.02}
design: grid
repeat: 1
seed: 0
figures: false
record: true

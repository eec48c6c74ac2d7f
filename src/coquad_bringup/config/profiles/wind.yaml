# wind: the wind-rejecting integral form of docs/robustness.md (its "TLQR + I" rows; with
# --controller pd add --set 'controller:pd.ki=[3.0,10.0,0.7,5.0]' for "PD + I").
#   python scripts/coquad_launch.py --profile wind --set 'sim:wind.velocity_ned_m_s=[-5.0,0.0,0.0]'
# campaigns/wind.yaml and wind_sweep.yaml fly it by name (coquad_campaign reads this file).
description: >-
  The integral form that rejects wind, turbulence, gusts and model mismatch
  (docs/robustness.md): the LQI Tracking LQR, Paparazzi's horizontal integral in the guidance,
  a stiffer position loop and the 40 deg bank limit.
set:
  # the LQI form of the Tracking LQR (coquad_control/integral.py)
  controller:tlqr.integral: true
  # a stiffer position loop: about 2.5 rad/s, damping 0.8, against the default 1.2 rad/s, 1.0
  # (0.8 and 0.5 reject the turbulence better but oscillate with 20 ms motor lag)
  guidance:pd.kp_rad_m: 0.65
  guidance:pd.kd_rad_s_m: 0.4
  # Paparazzi's horizontal integral, bounded at 0.25 rad, added after the bank limit
  guidance:pd.ki_1_s: 0.6
  guidance:pd.max_integral_rad: 0.25
  # the 40 deg hard cap: in a 5 m/s wind with moderate Dryden turbulence the gusts reach 11 to
  # 12 m/s; at the default 20 deg the bank saturated for tens of seconds and the circle left
  # its track by up to 27 m
  guidance:pd.max_bank_rad: 0.6981

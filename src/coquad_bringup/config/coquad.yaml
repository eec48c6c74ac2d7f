# coquad: one ROS 2 parameters file for every node of the graph.
# '/**' holds what several nodes share (the vehicle description); each node has its section.
# Units are in the names; frames: world NED, body FRD. Each package README documents its
# node's parameters (src/coquad_*/README.md); the vehicle ones are in src/coquad_model.
/**:
  ros__parameters:
    # [Hz] control rate: the sim's step and /clock rate, the controller's and guidance's dt
    control_rate_hz: 250.0
    # [kg] mass of one agent (quadrotor)
    vehicle.quad.mass_kg: 0.65
    # [kg m^2] principal inertia (Ixx, Iyy, Izz) of one agent, agent FRD frame
    vehicle.quad.inertia_kg_m2: [0.0075, 0.0075, 0.013]
    # [m] rotor arm length l (eq. 9, 21)
    vehicle.quad.arm_length_m: 0.23
    # [N s^2] rotor thrust coefficient b: T = b Omega^2 (eq. 13)
    vehicle.quad.thrust_coeff_n_s2: 3.13e-05
    # [N m s^2] rotor drag coefficient d: Q = d Omega^2 (eq. 9)
    vehicle.quad.drag_coeff_nm_s2: 7.5e-07
    # [kg m^2] rotor inertia J_r (eq. 10, 16)
    vehicle.quad.rotor_inertia_kg_m2: 6.0e-5
    # [rad/s] minimum rotor speed
    vehicle.quad.rotor_speed_min_rad_s: 0.0
    # [rad/s] maximum rotor speed
    vehicle.quad.rotor_speed_max_rad_s: 450.0
    # [s] first-order motor lag on rotor speed; 0 disables it
    vehicle.quad.motor_time_constant_s: 0.0
    # [kg] payload (beam) mass m_p
    vehicle.payload.mass_kg: 1.0
    # [m] beam width w (along y, eq. 3)
    vehicle.payload.width_m: 0.05
    # [m] beam height h (along z, eq. 3)
    vehicle.payload.height_m: 0.05
    # [m] beam length L (along x, eq. 3)
    vehicle.payload.length_m: 1.5
    # [m] payload CG from the beam's geometric centre, structure FRD frame
    vehicle.payload.cg_offset_m: [0.0, 0.0, 0.0]
    # [m] agent CG x in the structure frame (beam centre, FRD), one per agent
    vehicle.agent_x_m: [0.5, -0.5]
    # [m] agent CG y in the structure frame, one per agent
    vehicle.agent_y_m: [0.0, 0.0]
    # [m] agent CG z in the structure frame (down), one per agent
    vehicle.agent_z_m: [-0.06, -0.06]
    # [rad] relative yaw psi_j of each agent frame in the body frame (eq. 14)
    vehicle.agent_yaw_rad: [0.0, 0.0]
    # [m/s^2] gravitational acceleration
    vehicle.gravity_m_s2: 9.81
    # aerodynamics (src/coquad_model/coquad_model/aero.py; the plant uses them when the sim's
    # aero.enabled is true). [m^2] frame drag area Cd*A per body FRD axis
    vehicle.aero.frame_drag_area_m2: [0.04, 0.13, 0.17]
    # [N s/(m rad)] rotor drag (H-force) k_h: F = -k_h Omega v_inplane per rotor
    vehicle.aero.rotor_drag_coeff_n_s_m_rad: 1.25e-4
    # [kg/m^3] air density rho (ISA sea level)
    vehicle.aero.air_density_kg_m3: 1.225

/**/sim:
  ros__parameters:
    # Owned by coquad_sim (src/coquad_sim/README.md). The sim runs on the wall clock
    # (use_sim_time false) and publishes /clock; control_rate_hz comes from '/**'.
    # lockstep: advance step k only when every agent answered it (deterministic);
    # realtime: step on a wall-clock timer, latest command held
    mode: "lockstep"
    # start without calling coquad/start (lockstep: as soon as every agent_j/cmd has a
    # publisher and coquad/state a subscriber)
    autostart: false
    # [s] simulated duration of the run; 0: until shutdown. When reached the sim stops
    # stepping, reports "finished" on /diagnostics and keeps spinning
    duration_s: 0.0
    # [Hz] fixed RK4 step rate; an integer multiple of control_rate_hz
    physics_rate_hz: 1000.0
    # [s] wall time a lockstep step waits for a command before it names the missing agent
    # and applies that agent's failsafe: long, a slow node is not a dead one; the launcher
    # reports the deaths it sees at once (coquad/node_event) (runtime-changeable)
    lockstep_timeout_s: 10.0
    # [steps] lockstep back-pressure: at most this far ahead of the recorder's
    # coquad/record_progress, below the writers' history of 100; 0: off
    record_window_steps: 50
    # [s] time without a fresh valid command before an agent goes to its failsafe (sim time
    # of the steps in lockstep, wall time in realtime) (runtime-changeable)
    watchdog_timeout_s: 0.5
    # failsafe of a timed-out agent: hold (last valid command), level (its hover share of
    # the weight, zero moments), motors_off (zero thrust) (runtime-changeable)
    failsafe: "level"
    # [-] relative margin on the agent's thrust and moment range before a command is
    # rejected as out of range
    command_range_margin: 0.05
    # [steps] publish coquad/odom every this many control steps (5: 50 Hz at 250 Hz; 1: every
    # step). The state carries every step; the odometry is its ENU view for ROS tools
    odometry_decimation: 5
    # [steps] publish coquad/markers every this many control steps (25: 10 Hz at 250 Hz)
    marker_decimation: 25
    # [s] diagnostics period (sim time while running, wall time while idle)
    diagnostics_period_s: 1.0
    # [m] initial CG position, world NED; z = 0 is on the ground, z must be <= 0
    initial_position_ned_m: [0.0, 0.0, 0.0]
    # [rad] initial yaw psi (the vehicle starts level and at rest)
    initial_yaw_rad: 0.0
    # [N] constant external force on the CG (e.g. steady wind), world NED; off: zeros
    disturbance.force_ned_n: [0.0, 0.0, 0.0]
    # [N] standard deviation of the Gauss-Markov gust force per NED axis (0: off)
    disturbance.gust_std_n: 0.0
    # [s] correlation time of the gust
    disturbance.gust_time_constant_s: 1.0
    # [m] white noise on the published position (0: off)
    noise.position_std_m: 0.0
    # [m/s] white noise on the published velocity (0: off)
    noise.velocity_std_m_s: 0.0
    # [rad] white noise on the published Euler angles (0: off)
    noise.attitude_std_rad: 0.0
    # [rad/s] white noise on the published body rates (0: off)
    noise.rate_std_rad_s: 0.0
    # [-] seed of the disturbance and noise generators (same seed, same run)
    seed: 0
    # --- air and truth vehicle (issue 14; src/coquad_sim/coquad_sim/air_config.py); all off ---
    # frame and rotor drag (vehicle.aero.*) in still air; any wind turns them on
    aero.enabled: false
    # [m/s] steady wind, velocity of the air mass (blowing towards), world NED
    wind.velocity_ned_m_s: [0.0, 0.0, 0.0]
    # Dryden turbulence (MIL-HDBK-1797 low altitude): off, light, moderate, severe; seeded
    wind.turbulence: "off"
    # [m] altitude h of the Dryden scale lengths and intensities
    wind.turbulence_altitude_m: 10.0
    # [m/s] airspeed V of the Dryden filters; 0: the steady wind speed (at least 1 m/s)
    wind.turbulence_airspeed_m_s: 0.0
    # [m/s] peak of a discrete 1-cosine gust, world NED (0: no gust), from gust_start_s
    # for gust_duration_s [s]
    wind.gust_amplitude_ned_m_s: [0.0, 0.0, 0.0]
    wind.gust_start_s: 10.0
    wind.gust_duration_s: 2.0
    # the vehicle the plant flies, relative to the believed vehicle.* (model mismatch)
    truth.payload_mass_scale: 1.0
    truth.payload_cg_shift_m: [0.0, 0.0, 0.0]
    truth.quad_mass_scale: 1.0
    truth.inertia_scale: 1.0
    # [s] the flown motors' lag; negative: the believed vehicle.quad.motor_time_constant_s
    truth.motor_time_constant_s: -1.0
    # -- sensing (issue 15; coquad_sim.sensors): --sensing sets sensing.profile
    # ideal: the sim publishes coquad/state (no sensors); mocap: motion capture + IMU per agent; outd
    sensing.profile: "ideal"
    # [-] seed of the sensor noise generators
    sensing.seed: 1
    # [Hz] motion-capture rate
    sensing.mocap.rate_hz: 120.0
    # [s] motion-capture latency
    sensing.mocap.latency_s: 0.008
    # [m] position noise per axis
    sensing.mocap.position_std_m: 0.0005
    # [rad] attitude noise per axis (rotation vector, agent frame)
    sensing.mocap.attitude_std_rad: 0.002
    # [-] probability that one sample of one agent is lost
    sensing.mocap.dropout_probability: 0.01
    # [-] agent whose mocap body is lost during the outage (1-based; 0: none; -1: every agent)
    sensing.mocap.outage_agent: 0
    # [s] start of the outage
    sensing.mocap.outage_start_s: 0.0
    # [s] duration of the outage
    sensing.mocap.outage_duration_s: 0.0
    # [-] agent whose first sample at or after outlier_time_s is offset (0: none)
    sensing.mocap.outlier_agent: 0
    # [s] time of the injected outlier
    sensing.mocap.outlier_time_s: 0.0
    # [m] position offset of the injected outlier, world NED
    sensing.mocap.outlier_offset_ned_m: [1.0, 0.0, 0.0]
    # [rad/s/sqrt(Hz)] gyro white noise density (MEMS: 1e-4 .. 5e-4)
    sensing.imu.gyro_noise_density_rad_s_rthz: 0.0002
    # [rad/s] std of the initial gyro bias per axis
    sensing.imu.gyro_bias_std_rad_s: 0.005
    # [rad/s^2/sqrt(Hz)] gyro bias random walk density
    sensing.imu.gyro_bias_walk_rad_s2_rthz: 2.0e-05
    # [m/s^2/sqrt(Hz)] accelerometer white noise density (MEMS: 1e-3 .. 4e-3)
    sensing.imu.accel_noise_density_m_s2_rthz: 0.002
    # [m/s^2] std of the initial accelerometer bias per axis
    sensing.imu.accel_bias_std_m_s2: 0.05
    # [m/s^3/sqrt(Hz)] accelerometer bias random walk density
    sensing.imu.accel_bias_walk_m_s3_rthz: 0.0002
    # [Hz] GNSS rate
    sensing.gnss.rate_hz: 10.0
    # [s] GNSS latency
    sensing.gnss.latency_s: 0.1
    # [m] horizontal position noise per axis
    sensing.gnss.horizontal_std_m: 1.0
    # [m] vertical position noise
    sensing.gnss.vertical_std_m: 2.0
    # [m/s] velocity noise per axis
    sensing.gnss.velocity_std_m_s: 0.1
    # [deg] latitude of the NED origin
    sensing.gnss.origin_lat_deg: 52.0
    # [deg] longitude of the NED origin
    sensing.gnss.origin_lon_deg: 4.4
    # [m] altitude of the NED origin
    sensing.gnss.origin_alt_m: 0.0
    # [Hz] barometer rate
    sensing.baro.rate_hz: 50.0
    # [s] barometer latency
    sensing.baro.latency_s: 0.0
    # [Pa] pressure noise (1.2 Pa ~ 0.1 m)
    sensing.baro.noise_std_pa: 1.2
    # [Pa] pressure at the origin's altitude 0 (ISA)
    sensing.baro.sea_level_pressure_pa: 101325.0
    # [Hz] magnetometer rate
    sensing.mag.rate_hz: 50.0
    # [s] magnetometer latency
    sensing.mag.latency_s: 0.0
    # [T] field noise per axis
    sensing.mag.noise_std_t: 3.0e-07
    # [T] Earth magnetic field, world NED (here: north, none east, down)
    sensing.mag.field_ned_t: [1.9e-05, 0.0, 4.5e-05]
    # odometry profile: each agent's autopilot estimate (as PX4's vehicle_odometry)
    # [Hz] rate of each agent's odometry (PX4's vehicle_odometry: 100 Hz)
    sensing.odometry.rate_hz: 100.0
    # [s] odometry latency (the autopilot's estimator and the link)
    sensing.odometry.latency_s: 0.005
    # [m] std of the position error per axis
    sensing.odometry.position_std_m: 0.02
    # [rad] std of the attitude error per axis (rotation vector, agent frame)
    sensing.odometry.attitude_std_rad: 0.005
    # [m/s] std of the velocity error per axis
    sensing.odometry.velocity_std_m_s: 0.02
    # [rad/s] std of the body-rate error per axis
    sensing.odometry.rate_std_rad_s: 0.002
    # [s] correlation time of the errors (first-order Gauss-Markov; 0: white)
    sensing.odometry.correlation_time_s: 0.5
    # [-] agent whose odometry is lost during the outage (1-based; 0: none; -1: every agent)
    sensing.odometry.outage_agent: 0
    # [s] start of the outage
    sensing.odometry.outage_start_s: 0.0
    # [s] duration of the outage
    sensing.odometry.outage_duration_s: 0.0

/**/guidance:
  ros__parameters:
    use_sim_time: true
    # coquad_guidance (src/coquad_guidance/README.md). Same defaults as the code;
    # 'dynamic' parameters may change in flight (validated, refused with a reason).
    # control_rate_hz comes from '/**'.
    # [s] period of the guidance status on /diagnostics (in state time)
    diagnostics_period_s: 1.0
    # mission: setpoint | circle | waypoints | figure8
    mission: "setpoint"
    # [m] take-off altitude above z = 0
    takeoff_altitude_m: 3.0
    # [m] take-off done when the measured altitude is this close
    takeoff_tolerance_m: 0.3
    # [rad] mission heading (yaw, NED), held constant
    heading_rad: 0.0
    # [m] horizontal distance for 'arrived' (goto -> hold, join -> circle)
    arrival_radius_m: 0.5
    # [m] setpoint mission: goal (x, y) NED at take-off altitude
    setpoint_xy_ned_m: [50.0, 50.0]
    circle:
      # [m] circle mission: radius
      radius_m: 50.0
      # [m] circle mission: centre (x, y) NED; (0, 50) puts the start on the circle
      center_ned_m: [0.0, 50.0]
      # [m/s] circle mission: tangential speed
      speed_m_s: 5.0
      # [m/s^2] circle mission: tangential acceleration of the speed ramp
      accel_m_s2: 1.0
      # circle mission: clockwise seen from above (north -> east)
      clockwise: true
      # [m] circle mission: the reference slows when it leads the vehicle by more than this arc, stops at twice it (Paparazzi's carrot bound; 0: off)
      max_lead_m: 2.0
    waypoints:
      # [m] waypoints mission: flat list of x, y, z NED triplets, flown in order
      ned_m: [10.0, 0.0, -3.0, 10.0, 10.0, -4.0, 0.0, 10.0, -4.0, 0.0, 0.0, -3.0]
      # [m] waypoints mission: distance at which the next waypoint becomes active
      switch_radius_m: 1.0
    figure8:
      # [m] figure-eight mission: crossing point (x, y) NED; (0, 0): the start
      center_ned_m: [0.0, 0.0]
      # [m] figure-eight mission: length (north)
      length_m: 40.0
      # [m] figure-eight mission: width (east)
      width_m: 20.0
      # [m/s] figure-eight mission: speed at the crossing (the highest)
      peak_speed_m_s: 4.0
      # [m/s^2] figure-eight mission: ramp of the crossing speed
      accel_m_s2: 1.0
    flight_area:
      # [m] flight area centre (x, y) NED
      center_ned_m: [0.0, 0.0]
      # [m] goals farther than this from the centre are refused
      max_radius_m: 200.0
      # [m] lowest goal altitude
      min_altitude_m: 0.5
      # [m] highest goal altitude
      max_altitude_m: 50.0
    h_ref:
      # horizontal reference form: cascade (current) | route (2017)
      form: "cascade"
      # [rad/s] horizontal reference omega, in [0.1, 5] (67 deg/s, Paparazzi default) (dynamic)
      omega_rad_s: 1.1693705988362009
      # [-] horizontal reference damping, in [0.7, 1.2] (dynamic)
      zeta: 0.85
      # [s] speed set-point mode time constant (dynamic)
      tau_s: 0.5
      # [m/s] horizontal reference speed limit (dynamic)
      max_speed_m_s: 5.0
      # [m/s^2] horizontal reference acceleration limit (g tan 30 deg) (dynamic)
      max_accel_m_s2: 5.66
    v_ref:
      # [rad/s] vertical reference omega (100 deg/s, Paparazzi default) (dynamic)
      omega_rad_s: 1.7453292519943295
      # [-] vertical reference damping (dynamic)
      zeta: 0.85
      # [m/s^2] most upward z accel (-2 g, NED) (dynamic)
      min_accel_m_s2: -19.62
      # [m/s^2] most downward z accel (+0.8 g, NED) (dynamic)
      max_accel_m_s2: 7.848000000000001
      # [m/s] fastest climb (NED, < 0) (dynamic)
      min_speed_m_s: -3.0
      # [m/s] fastest descent (NED, > 0) (dynamic)
      max_speed_m_s: 3.0
      # [m] climb-rate mode: max |z_ref - z| (dynamic)
      max_z_diff_m: 2.0
    pd:
      # [rad/m] position gain = omega^2/g, omega 1.2 rad/s (dynamic)
      kp_rad_m: 0.14678899082568805
      # [rad s/m] speed error gain = 2 zeta omega/g, zeta 1 (dynamic)
      kd_rad_s_m: 0.24464831804281342
      # [rad s/m] reference speed feed-forward (dynamic)
      kv_rad_s_m: 0.0
      # [rad s^2/m] reference accel feed-forward (1/g) (dynamic)
      ka_rad_s2_m: 0.1019367991845056
      # [1/s] Paparazzi integral gain on the PD output, GUIDANCE_H_IGAIN * f / 2^16 (0: off) (dynamic)
      ki_1_s: 0.0
      # [rad] bound of the integral term = 20 deg, Paparazzi: the bank limit (dynamic)
      max_integral_rad: 0.3490658503988659
      # [m] position error clamp (dynamic)
      max_pos_err_m: 16.0
      # [m/s] speed error clamp (dynamic)
      max_speed_err_m_s: 16.0
      # [rad] per-axis bank limit (20 deg; <= 40 deg) = 20 deg (dynamic)
      max_bank_rad: 0.3490658503988659
    att_ref:
      # [rad/s] attitude reference omega_n (roll, pitch, yaw) (dynamic)
      omega_rad_s: [7.0, 7.0, 4.0]
      # [-] attitude reference damping (roll, pitch, yaw) (dynamic)
      zeta: [0.9, 0.9, 0.9]
      # [rad/s] attitude reference rate limits (roll, pitch, yaw) = (400, 400, 180) deg/s (dynamic)
      max_rate_rad_s: [6.981317007977318, 6.981317007977318, 3.141592653589793]
      # [rad/s^2] attitude reference accel limits (roll, pitch, yaw)
      # = (2000, 2000, 1800) deg/s^2 (dynamic)
      max_accel_rad_s2: [34.90658503988659, 34.90658503988659, 31.41592653589793]

/**/controller:
  ros__parameters:
    use_sim_time: true
    # (controller section: owned by coquad_control, see src/coquad_control/README.md)
    # control law: "tlqr" (Tracking LQR, eq. 34) or "pd" (eq. 22-24); run-time changes validated
    controller: "tlqr"
    # "discrete": dlqr on the ZOH model at control_rate_hz, cost Q dt, R dt (errata 17);
    # "continuous": lqr (eq. 28-31), refused if its sampled loop is unstable (it is at 250 Hz)
    tlqr.design: "discrete"
    # diag of Q, attitude (phi, phi_dot, theta, theta_dot, psi, psi_dot), eq. 35
    tlqr.attitude_q_diag: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    # diag of R, attitude (U2, U3, U4), eq. 36
    tlqr.attitude_r_diag: [1.0e-3, 1.0e-4, 1.0e-3]
    # diag of Q, altitude (z, z_dot), eq. 37
    tlqr.altitude_q_diag: [1.0, 1.0]
    # R, altitude (U1), eq. 38
    tlqr.altitude_r: 6.0e-5
    # PD gains (roll, pitch, yaw [N m/rad], altitude [N/m]), from python -m coquad_control.tune_pd
    pd.kp: [6.49, 21.4, 1.35, 11.3]
    # PD derivative gains (roll, pitch, yaw [N m s/rad], altitude [N s/m])
    pd.kd: [0.673, 6.73, 1.71, 10.2]
    # add I * euler_accel_d (reference angular acceleration) to the moments
    accel_feedforward: true
    # lower bound of cos(phi) cos(theta) in the U_F tilt correction (errata 12)
    min_tilt_cos: 0.5
    # [s] wall time to wait for the reference of step k-1 before using the newest one: long,
    # a slow guidance is not a dead one; after a time-out the newest is used at once
    reference_timeout_s: 10.0
    # [s] sim time the last good command is held on non-finite state or reference
    hold_timeout_s: 0.5
    # open-loop failsafe thrust (state unusable) as a fraction of M g: sinks at 0.05 g
    failsafe_thrust_ratio: 0.95
    # [m/s] failsafe descent rate (NED, down) when the state is usable
    failsafe_descent_rate_m_s: 0.5
    # --- integral action (issue 14; not in the paper: false / zeros fly it as printed) ---
    # LQI form of the TLQR (coquad_control/integral.py): integral of the angle and z errors
    tlqr.integral: false
    # diag of Q_i, integrals of the (phi, theta, psi) errors; Q_i of the z integral
    tlqr.attitude_qi_diag: [1.0, 1.0, 1.0]
    tlqr.altitude_qi: 1.0
    # PD integral gains (roll, pitch, yaw [N m/(rad s)], altitude [N/(m s)])
    pd.ki: [0.0, 0.0, 0.0, 0.0]
    # anti-windup bound of each integral term (U1 [N], Mx, My, Mz [N m]), TLQR and PD
    integral_limit: [6.0, 1.0, 4.0, 0.3]
    # [m] the integrators are held at zero below this altitude (on the ground)
    integral_min_altitude_m: 0.05

/**/allocator:
  ros__parameters:
    use_sim_time: true
    # (allocator section: owned by coquad_control, see src/coquad_control/README.md)
    # "weighted": D = W^-1 A^T (A W^-1 A^T)^-1 (any layout); "paper": eq. 17 closed form
    # (2 agents on the x axis, balanced about the CG; other layouts refused)
    mode: "weighted"
    # omega_Mxy / omega_F = w_M / w_F of eq. 17; 0 = 2 / l^2 (equal rotor effort, 37.8)
    moment_force_weight_ratio: 0.0
    # with motor lag (vehicle.quad.motor_time_constant_s > 0): the yaw set-point that makes
    # drag plus the rotors' spin-up reaction deliver the commanded yaw moment
    yaw_reaction_compensation: true

/**/recorder:
  ros__parameters:
    use_sim_time: true

/**/estimator:
  ros__parameters:
    use_sim_time: true
    # coquad_estimation (src/coquad_estimation/README.md): the filter's model of the sensors;
    # --sensing sets profile. control_rate_hz and the vehicle come from '/**'.
    # mocap: motion capture + IMU; outdoor: GNSS + barometer + magnetometer + IMU;
    # odometry: every agent's own estimate (agent_j/odometry, e.g. the PX4 bridge's)
    profile: "mocap"
    # manifest: the sim's coquad/sensor_step (lockstep); imu: every agent's IMU of one stamp
    # (hardware); odometry: every agent's odometry of one stamp (the PX4 stand-in); timer: at
    # control_rate_hz on the system clock (odometry profile, real vehicles, use_sim_time false)
    step_source: "manifest"
    # the plant waits for every agent's command before its next step (the odometry profile
    # then waits for them too: the same in every run); false in real time. --mode sets it
    lockstep: true
    # [s] how far back a delayed measurement is fused where it belongs (>= the largest latency);
    # odometry: how far back the predictor keeps the agent commands
    history_s: 0.3
    # [-] innovation gate: chi-square 0.999 quantile times this (0: no gate); odometry: an
    # agent's CG pose against the prediction, 6 degrees of freedom
    gate_scale: 1.0
    # [-] a sensor rejected this many times in a row is accepted once without the gate (re-acquisitio
    gate_reset_count: 30
    # [s] an agent without an accepted position fix this long is reported lost (odometry: also
    # how long a step waits for a silent agent, how far ahead a sample may be stamped)
    agent_timeout_s: 0.1
    # [s] no accepted position fix from any agent this long: the state is degraded (position and velo
    position_timeout_s: 0.25
    # [s] period of the estimator status on /diagnostics (state time)
    diagnostics_period_s: 0.1
    # [m] prior CG position, world NED (any: the first fixes correct it)
    initial_position_ned_m: [0.0, 0.0, 0.0]
    # [rad] prior yaw
    initial_yaw_rad: 0.0
    # [m] prior position std
    initial_position_std_m: 0.05
    # [m/s] prior velocity std
    initial_velocity_std_m_s: 0.05
    # [rad] prior roll and pitch std
    initial_attitude_std_rad: 0.02
    # [rad] prior yaw std
    initial_yaw_std_rad: 0.1
    # [rad/s/sqrt(Hz)] gyro white noise density
    imu.gyro_noise_density_rad_s_rthz: 0.0002
    # [rad/s] prior gyro bias std
    imu.gyro_bias_std_rad_s: 0.005
    # [rad/s^2/sqrt(Hz)] gyro bias random walk density
    imu.gyro_bias_walk_rad_s2_rthz: 2.0e-05
    # [m/s^2/sqrt(Hz)] accelerometer white noise density
    imu.accel_noise_density_m_s2_rthz: 0.002
    # [m/s^2/sqrt(Hz)] process noise of the virtual CG accelerometer's model error (its neglected alpha x r: fast rotations of the beam), added to the IMUs' own density (0: none; at 0 the gate rejects the mocap on the 70 m set-point's transit)
    imu.accel_model_noise_m_s2_rthz: 0.02
    # [m/s^2] prior accelerometer bias std
    imu.accel_bias_std_m_s2: 0.05
    # [m/s^3/sqrt(Hz)] accelerometer bias random walk density
    imu.accel_bias_walk_m_s3_rthz: 0.0002
    # [m] mocap position noise
    mocap.position_std_m: 0.0005
    # [rad] mocap attitude noise
    mocap.attitude_std_rad: 0.002
    # [m] GNSS horizontal noise
    gnss.horizontal_std_m: 1.0
    # [m] GNSS vertical noise
    gnss.vertical_std_m: 2.0
    # [m/s] GNSS velocity noise
    gnss.velocity_std_m_s: 0.1
    # [deg] latitude of the NED origin
    gnss.origin_lat_deg: 52.0
    # [deg] longitude of the NED origin
    gnss.origin_lon_deg: 4.4
    # [m] altitude of the NED origin
    gnss.origin_alt_m: 0.0
    # [m] barometric altitude noise
    baro.std_m: 0.1
    # [Pa] pressure at the origin's altitude 0 (ISA)
    baro.sea_level_pressure_pa: 101325.0
    # [T] magnetometer noise per axis
    mag.noise_std_t: 3.0e-07
    # [T] Earth field, world NED
    mag.field_ned_t: [1.9e-05, 0.0, 4.5e-05]
    # odometry profile: the figures used where a message's covariance is unknown (<= 0)
    # [m] position std
    odometry.position_std_m: 0.02
    # [rad] attitude std per axis
    odometry.attitude_std_rad: 0.005
    # [m/s] velocity std per axis
    odometry.velocity_std_m_s: 0.02
    # [rad/s] body-rate std per axis
    odometry.rate_std_rad_s: 0.002

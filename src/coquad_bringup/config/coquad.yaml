# coquad: one ROS 2 parameters file for every node of the graph. GENERATED from
# the schema (python -m coquad_bringup.schema_docs): edit a parameter where it is
# defined, next to the config field it fills, not here. '/**' holds what several
# nodes share; each node has its section. Units are in the names ([unit] in each
# comment), frames: world NED, body FRD. Each package README has the same table.
/**:
  ros__parameters:
    # [Hz] control rate: the sim's step and /clock rate, the controller's discrete design rate, the
    # guidance's dt = 1 / control_rate_hz ([1, 10000])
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
    vehicle.quad.rotor_inertia_kg_m2: 6.0e-05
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
    # [m^2] frame drag area Cd*A per body FRD axis: F_i = -rho/2 CdA_i |v_i| v_i
    vehicle.aero.frame_drag_area_m2: [0.04, 0.13, 0.17]
    # [N s/(m rad)] rotor drag (H-force) k_h: F = -k_h Omega v_inplane per rotor
    vehicle.aero.rotor_drag_coeff_n_s_m_rad: 0.000125
    # [kg/m^3] air density rho (ISA sea level)
    vehicle.aero.air_density_kg_m3: 1.225

/**/sim:
  ros__parameters:
    # coquad_sim (src/coquad_sim/README.md). The sim runs on the wall clock (use_sim_time false) and
    # publishes /clock.
    # lockstep: advance step k only when every agent answered it (deterministic); realtime: step on
    # a wall-clock timer, latest command held (lockstep / realtime)
    mode: "lockstep"
    # start without waiting for the coquad/start service (lockstep: once every agent_j/cmd has a
    # publisher and coquad/state a subscriber)
    autostart: false
    # [s] simulated duration of the run; 0: until shutdown (the sim then stops stepping, reports
    # finished on /diagnostics and keeps spinning) ([0, inf])
    duration_s: 0.0
    # [s] wall time a lockstep step waits for a command before it names the agent and applies that
    # agent's failsafe: long, since a slow node is not a dead one (the launcher reports the deaths
    # it sees at once, coquad/node_event) ([0.001, 3600]; may change in flight)
    lockstep_timeout_s: 10.0
    # [steps] realtime: the first steps are paced by the agents' answers, as in lockstep, before
    # the step timer starts (the chain's first steps cost two to seven times a steady one, more
    # than a 500 Hz period); the timer also starts when an answer takes lockstep_timeout_s; 0: the
    # timer from step 0 ([0, 100000])
    realtime_warmup_steps: 10
    # [steps] lockstep: run at most this far ahead of the recorder's coquad/record_progress (back-
    # pressure, so the record loses nothing); must stay below the writers' history (CONTROL,
    # TELEMETRY: 100); 0: off ([0, 90])
    record_window_steps: 50
    # [s] time without a fresh valid command before an agent goes to its failsafe (sim time in
    # lockstep, wall time in realtime) ([0.001, 3600]; may change in flight)
    watchdog_timeout_s: 0.5
    # what a timed-out agent does: hold (last valid command), level (hover share of the weight,
    # zero moments), motors_off (zero thrust) (hold / level / motors_off; may change in flight)
    failsafe: "level"
    # [-] relative margin on the agent's thrust and moment range before a command is rejected as
    # out of range ([0, 1])
    command_range_margin: 0.05
    # [steps] publish coquad/odom every this many control steps (5: 50 Hz at 250 Hz; 1: every step)
    # ([1, 100000])
    odometry_decimation: 5
    # [steps] publish coquad/markers every this many control steps ([1, 100000]; may change in
    # flight)
    marker_decimation: 25
    # [s] diagnostics period (sim time while running, wall time while idle) ([0.01, 3600])
    diagnostics_period_s: 1.0
    # plant faults, timed: 'at T s: agent J off' (its rotors stop, its mass stays), '... agent J
    # link lost' (it holds its last command, then flies the failsafe), '... agent J rotor I stops',
    # '... agent J rotor I thrust F' (keeps the fraction F of its thrust and drag torque); a rotor
    # fault with ', reported' is reported by its ESC, else unannounced; without 'at T s:' from the
    # start (coquad_sim.faults)
    faults: []
    # [s] heartbeat of agent_j/status (sim time): every agent's report this often, and a changed
    # one at its step ([0.001, 3600])
    status_period_s: 0.5
    # [Hz] fixed RK4 step rate; an integer multiple of control_rate_hz ([1, 1e+06])
    physics_rate_hz: 1000.0
    # [m] initial CG position, world NED; z = 0 is on the ground, z must be <= 0
    initial_position_ned_m: [0.0, 0.0, 0.0]
    # [rad] initial yaw psi (level attitude, at rest)
    initial_yaw_rad: 0.0
    # [N] constant external force (e.g. steady wind) on the CG, world NED
    disturbance.force_ned_n: [0.0, 0.0, 0.0]
    # [N] standard deviation of the gust force per NED axis (0: off) ([0, inf])
    disturbance.gust_std_n: 0.0
    # [s] correlation time of the first-order Gauss-Markov gust ([0.001, inf])
    disturbance.gust_time_constant_s: 1.0
    # [m] white noise on the published position (0: off) ([0, inf])
    noise.position_std_m: 0.0
    # [m/s] white noise on the published velocity ([0, inf])
    noise.velocity_std_m_s: 0.0
    # [rad] white noise on the published Euler angles ([0, inf])
    noise.attitude_std_rad: 0.0
    # [rad/s] white noise on the published body rates ([0, inf])
    noise.rate_std_rad_s: 0.0
    # [-] seed of the disturbance and noise generators ([0, 2.14748e+09])
    seed: 0
    # frame and rotor drag (vehicle.aero.*) in still air; any wind turns them on
    aero.enabled: false
    # [m/s] steady wind, velocity of the air mass (blowing towards), world NED
    wind.velocity_ned_m_s: [0.0, 0.0, 0.0]
    # Dryden turbulence (MIL-HDBK-1797 low altitude): off, light, moderate, severe (W20 = 15, 30,
    # 45 kt); seeded by seed (off / light / moderate / severe)
    wind.turbulence: "off"
    # [m] altitude h of the Dryden scale lengths and intensities (the low-altitude model: below
    # 1000 ft) ([1, 304.8])
    wind.turbulence_altitude_m: 10.0
    # [m/s] airspeed V of the Dryden filters; 0: the steady wind speed (frozen turbulence carried
    # by the mean wind), at least 1 m/s ([0, inf])
    wind.turbulence_airspeed_m_s: 0.0
    # [m/s] peak of a discrete 1-cosine gust, world NED (0: no gust)
    wind.gust_amplitude_ned_m_s: [0.0, 0.0, 0.0]
    # [s] sim time the gust starts ([0, inf])
    wind.gust_start_s: 10.0
    # [s] gust length 2H/V: it rises for half of it and falls back ([0.001, inf])
    wind.gust_duration_s: 2.0
    # [-] the flown payload's mass over the believed vehicle.payload.mass_kg ([0, inf])
    truth.payload_mass_scale: 1.0
    # [m] the flown payload's CG minus the believed vehicle.payload.cg_offset_m, structure FRD
    truth.payload_cg_shift_m: [0.0, 0.0, 0.0]
    # [-] the flown agents' mass over the believed vehicle.quad.mass_kg ([0.001, inf])
    truth.quad_mass_scale: 1.0
    # [-] the flown agents' inertia over the believed vehicle.quad.inertia_kg_m2 ([0.001, inf])
    truth.inertia_scale: 1.0
    # [s] the flown motors' lag; negative: the believed vehicle.quad.motor_time_constant_s
    truth.motor_time_constant_s: -1.0
    # ideal: the sim publishes coquad/state (no sensors); mocap: motion capture + IMU per agent;
    # outdoor: GNSS + barometer + magnetometer + IMU per agent; odometry: each agent's own
    # autopilot estimate (agent_j/odometry, as the PX4 bridge publishes it). Not ideal: the sim
    # publishes the true state on coquad/ground_truth and the estimator publishes coquad/state
    # (ideal / mocap / outdoor / odometry)
    sensing.profile: "ideal"
    # [-] seed of the sensor noise generators ([0, 2.14748e+09])
    sensing.seed: 1
    # [Hz] motion-capture rate ([1, 1000])
    sensing.mocap.rate_hz: 120.0
    # [s] motion-capture latency ([0, 1])
    sensing.mocap.latency_s: 0.008
    # [m] motion-capture position noise per axis ([0, inf])
    sensing.mocap.position_std_m: 0.0005
    # [rad] motion-capture attitude noise per axis (rotation vector, agent frame) ([0, inf])
    sensing.mocap.attitude_std_rad: 0.002
    # [-] probability that one sample of one agent is lost ([0, 1])
    sensing.mocap.dropout_probability: 0.01
    # [-] agent whose mocap body is lost during the outage (1-based; 0: none; -1: every agent)
    # ([-1, 1000])
    sensing.mocap.outage_agent: 0
    # [s] start of the outage ([0, inf])
    sensing.mocap.outage_start_s: 0.0
    # [s] duration of the outage ([0, inf])
    sensing.mocap.outage_duration_s: 0.0
    # [-] agent whose first sample at or after outlier_time_s is offset (0: none) ([0, 1000])
    sensing.mocap.outlier_agent: 0
    # [s] time of the injected outlier ([0, inf])
    sensing.mocap.outlier_time_s: 0.0
    # [m] position offset of the injected outlier, world NED
    sensing.mocap.outlier_offset_ned_m: [1.0, 0.0, 0.0]
    # [rad/s/sqrt(Hz)] gyro white noise density (MEMS: 1e-4 .. 5e-4) ([0, inf])
    sensing.imu.gyro_noise_density_rad_s_rthz: 0.0002
    # [rad/s] std of the initial gyro bias per axis ([0, inf])
    sensing.imu.gyro_bias_std_rad_s: 0.005
    # [rad/s^2/sqrt(Hz)] gyro bias random walk density ([0, inf])
    sensing.imu.gyro_bias_walk_rad_s2_rthz: 2.0e-05
    # [m/s^2/sqrt(Hz)] accelerometer white noise density (MEMS: 1e-3 .. 4e-3) ([0, inf])
    sensing.imu.accel_noise_density_m_s2_rthz: 0.002
    # [m/s^2] std of the initial accelerometer bias per axis ([0, inf])
    sensing.imu.accel_bias_std_m_s2: 0.05
    # [m/s^3/sqrt(Hz)] accelerometer bias random walk density ([0, inf])
    sensing.imu.accel_bias_walk_m_s3_rthz: 0.0002
    # [Hz] GNSS rate ([0.1, 100])
    sensing.gnss.rate_hz: 10.0
    # [s] GNSS latency ([0, 1])
    sensing.gnss.latency_s: 0.1
    # [m] GNSS horizontal position noise per axis ([0, inf])
    sensing.gnss.horizontal_std_m: 1.0
    # [m] GNSS vertical position noise ([0, inf])
    sensing.gnss.vertical_std_m: 2.0
    # [m/s] GNSS velocity noise per axis ([0, inf])
    sensing.gnss.velocity_std_m_s: 0.1
    # [deg] latitude of the NED origin ([-89, 89])
    sensing.gnss.origin_lat_deg: 52.0
    # [deg] longitude of the NED origin ([-180, 180])
    sensing.gnss.origin_lon_deg: 4.4
    # [m] altitude of the NED origin
    sensing.gnss.origin_alt_m: 0.0
    # [Hz] barometer rate ([0.1, 1000])
    sensing.baro.rate_hz: 50.0
    # [s] barometer latency ([0, 1])
    sensing.baro.latency_s: 0.0
    # [Pa] pressure noise (1.2 Pa ~ 0.1 m) ([0, inf])
    sensing.baro.noise_std_pa: 1.2
    # [Pa] pressure at the origin's altitude 0 (ISA) ([10000, 200000])
    sensing.baro.sea_level_pressure_pa: 101325.0
    # [Hz] magnetometer rate ([0.1, 1000])
    sensing.mag.rate_hz: 50.0
    # [s] magnetometer latency ([0, 1])
    sensing.mag.latency_s: 0.0
    # [T] magnetometer field noise per axis ([0, inf])
    sensing.mag.noise_std_t: 3.0e-07
    # [T] Earth magnetic field, world NED (here: north, none east, down)
    sensing.mag.field_ned_t: [1.9e-05, 0.0, 4.5e-05]
    # [Hz] rate of each agent's odometry (PX4's vehicle_odometry: 100 Hz) ([1, 1000])
    sensing.odometry.rate_hz: 100.0
    # [s] odometry latency (the autopilot's estimator and the link) ([0, 1])
    sensing.odometry.latency_s: 0.005
    # [m] std of an agent odometry's position error per axis ([0, inf])
    sensing.odometry.position_std_m: 0.02
    # [rad] std of the attitude error per axis (rotation vector, agent frame) ([0, inf])
    sensing.odometry.attitude_std_rad: 0.005
    # [m/s] std of the velocity error per axis ([0, inf])
    sensing.odometry.velocity_std_m_s: 0.02
    # [rad/s] std of the body-rate error per axis ([0, inf])
    sensing.odometry.rate_std_rad_s: 0.002
    # [s] correlation time of the errors (first-order Gauss-Markov: a filter's error is not white;
    # 0: white) ([0, 1000])
    sensing.odometry.correlation_time_s: 0.5
    # [-] agent whose odometry is lost during the outage (1-based; 0: none; -1: every agent) ([-1,
    # 1000])
    sensing.odometry.outage_agent: 0
    # [s] start of the outage ([0, inf])
    sensing.odometry.outage_start_s: 0.0
    # [s] duration of the outage ([0, inf])
    sensing.odometry.outage_duration_s: 0.0

/**/guidance:
  ros__parameters:
    use_sim_time: true
    # coquad_guidance (src/coquad_guidance/README.md).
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
    # [m] circle mission: radius
    circle.radius_m: 50.0
    # [m] circle mission: centre (x, y) NED; (0, 50) puts the start on the circle
    circle.center_ned_m: [0.0, 50.0]
    # [m/s] circle mission: tangential speed
    circle.speed_m_s: 5.0
    # [m/s^2] circle mission: tangential acceleration of the speed ramp
    circle.accel_m_s2: 1.0
    # circle mission: clockwise seen from above (north -> east)
    circle.clockwise: true
    # [m] circle mission: the reference slows when it leads the vehicle by more than this arc,
    # stops at twice it (Paparazzi's carrot bound; 0: off)
    circle.max_lead_m: 2.0
    # [m] waypoints mission: flat list of x, y, z NED triplets, flown in order
    waypoints.ned_m: [10.0, 0.0, -3.0, 10.0, 10.0, -4.0, 0.0, 10.0, -4.0, 0.0, 0.0, -3.0]
    # [m] waypoints mission: distance at which the next waypoint becomes active
    waypoints.switch_radius_m: 1.0
    # [m] figure-eight mission: crossing point (x, y) NED; (0, 0): the start
    figure8.center_ned_m: [0.0, 0.0]
    # [m] figure-eight mission: length (north)
    figure8.length_m: 40.0
    # [m] figure-eight mission: width (east)
    figure8.width_m: 20.0
    # [m/s] figure-eight mission: speed at the crossing (the highest)
    figure8.peak_speed_m_s: 4.0
    # [m/s^2] figure-eight mission: ramp of the crossing speed
    figure8.accel_m_s2: 1.0
    # [m] flight area centre (x, y) NED
    flight_area.center_ned_m: [0.0, 0.0]
    # [m] goals farther than this from the centre are refused
    flight_area.max_radius_m: 200.0
    # [m] lowest goal altitude
    flight_area.min_altitude_m: 0.5
    # [m] highest goal altitude
    flight_area.max_altitude_m: 50.0
    # horizontal reference form: cascade (current) | route (2017)
    h_ref.form: "cascade"
    # [rad/s] horizontal reference omega, in [0.1, 5] ([0.1, 5]; may change in flight)
    h_ref.omega_rad_s: 1.1693705988362009
    # [-] horizontal reference damping, in [0.7, 1.2] ([0.7, 1.2]; may change in flight)
    h_ref.zeta: 0.85
    # [s] speed set-point mode time constant (may change in flight)
    h_ref.tau_s: 0.5
    # [m/s] horizontal reference speed limit (may change in flight)
    h_ref.max_speed_m_s: 5.0
    # [m/s^2] horizontal reference acceleration limit (g tan 30 deg) (may change in flight)
    h_ref.max_accel_m_s2: 5.66
    # [rad/s] vertical reference omega (may change in flight)
    v_ref.omega_rad_s: 1.7453292519943295
    # [-] vertical reference damping (may change in flight)
    v_ref.zeta: 0.85
    # [m/s^2] most upward z accel (-2 g, NED) (may change in flight)
    v_ref.min_accel_m_s2: -19.62
    # [m/s^2] most downward z accel (+0.8 g, NED) (may change in flight)
    v_ref.max_accel_m_s2: 7.848000000000001
    # [m/s] fastest climb (NED, < 0) (may change in flight)
    v_ref.min_speed_m_s: -3.0
    # [m/s] fastest descent (NED, > 0) (may change in flight)
    v_ref.max_speed_m_s: 3.0
    # [m] climb-rate mode: max |z_ref - z| (may change in flight)
    v_ref.max_z_diff_m: 2.0
    # [rad/m] position gain (may change in flight)
    pd.kp_rad_m: 0.14678899082568805
    # [rad s/m] speed error gain (may change in flight)
    pd.kd_rad_s_m: 0.24464831804281342
    # [rad s/m] reference speed feed-forward (may change in flight)
    pd.kv_rad_s_m: 0.0
    # [rad s^2/m] reference accel feed-forward (1/g) (may change in flight)
    pd.ka_rad_s2_m: 0.1019367991845056
    # [1/s] Paparazzi integral gain on the PD output, GUIDANCE_H_IGAIN * f / 2^16 (0: off) (may
    # change in flight)
    pd.ki_1_s: 0.0
    # [rad] bound of the integral term (Paparazzi: the bank limit, 20 deg) (may change in flight)
    pd.max_integral_rad: 0.3490658503988659
    # [m] position error clamp (may change in flight)
    pd.max_pos_err_m: 16.0
    # [m/s] speed error clamp (may change in flight)
    pd.max_speed_err_m_s: 16.0
    # [rad] per-axis bank limit (20 deg; <= 40 deg) ([0, 0.698132]; may change in flight)
    pd.max_bank_rad: 0.3490658503988659
    # [rad/s] attitude reference omega_n (roll, pitch, yaw) (may change in flight)
    att_ref.omega_rad_s: [7.0, 7.0, 4.0]
    # [-] attitude reference damping (roll, pitch, yaw) (may change in flight)
    att_ref.zeta: [0.9, 0.9, 0.9]
    # [rad/s] attitude reference rate limits (roll, pitch, yaw) (may change in flight)
    att_ref.max_rate_rad_s: [6.981317007977318, 6.981317007977318, 3.141592653589793]
    # [rad/s^2] attitude reference accel limits (roll, pitch, yaw) (may change in flight)
    att_ref.max_accel_rad_s2: [34.90658503988659, 34.90658503988659, 31.41592653589793]

/**/controller:
  ros__parameters:
    use_sim_time: true
    # coquad_control (src/coquad_control/README.md).
    # control law: 'tlqr' (eq. 34) or 'pd' (eq. 22-24) (may change in flight)
    controller: "tlqr"
    # 'discrete' (dlqr on the ZOH model at control_rate_hz, errata 17) or 'continuous' (lqr, eq.
    # 28-31; refused if its sampled loop is unstable) (may change in flight)
    tlqr.design: "discrete"
    # diag of Q, attitude (phi, phi_dot, theta, theta_dot, psi, psi_dot), eq. 35 (may change in
    # flight)
    tlqr.attitude_q_diag: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    # diag of R, attitude (U2, U3, U4), eq. 36 (may change in flight)
    tlqr.attitude_r_diag: [0.001, 0.0001, 0.001]
    # diag of Q, altitude (z, z_dot), eq. 37 (may change in flight)
    tlqr.altitude_q_diag: [1.0, 1.0]
    # R, altitude (U1), eq. 38 ([0, inf]; may change in flight)
    tlqr.altitude_r: 6.0e-05
    # LQI form (integral.py, not in the paper): integral of the angle and z errors; false: eq. 34
    # as designed in the paper (may change in flight)
    tlqr.integral: false
    # diag of Q_i, integrals of the (phi, theta, psi) errors (tlqr.integral) (may change in flight)
    tlqr.attitude_qi_diag: [1.0, 1.0, 1.0]
    # Q_i, integral of the z error (tlqr.integral) ([0, inf]; may change in flight)
    tlqr.altitude_qi: 1.0
    # PD proportional gains (roll, pitch, yaw [N m/rad], altitude [N/m]); from python -m
    # coquad_control.tune_pd (may change in flight)
    pd.kp: [6.49, 21.4, 1.35, 11.3]
    # PD derivative gains (roll, pitch, yaw [N m s/rad], altitude [N s/m]) (may change in flight)
    pd.kd: [0.673, 6.73, 1.71, 10.2]
    # PD integral gains (roll, pitch, yaw [N m/(rad s)], altitude [N/(m s)]); zeros: eq. 22-24 as
    # printed (may change in flight)
    pd.ki: [0.0, 0.0, 0.0, 0.0]
    # anti-windup bound of each integral term (U1 [N], Mx, My, Mz [N m]), TLQR and PD (may change
    # in flight)
    integral_limit: [6.0, 1.0, 4.0, 0.3]
    # [m] the integrators are held at zero below this altitude (on the ground) ([0, inf]; may
    # change in flight)
    integral_min_altitude_m: 0.05
    # add I * euler_accel_d to the moments (reference acceleration feed-forward) (may change in
    # flight)
    accel_feedforward: true
    # lower bound of cos(phi) cos(theta) in the U_F tilt correction (errata 12) ([0, inf]; may
    # change in flight)
    min_tilt_cos: 0.5
    # [s] wall time to wait for the reference of step k-1 before using the newest: long, so a slow
    # guidance keeps the run deterministic; after a time-out the newest is used at once until
    # references come again ([0, inf]; may change in flight)
    reference_timeout_s: 10.0
    # [s] sim time the last good command is held on non-finite input ([0, inf]; may change in
    # flight)
    hold_timeout_s: 0.5
    # open-loop failsafe thrust (no usable state) as a fraction of M g ([0, inf]; may change in
    # flight)
    failsafe_thrust_ratio: 0.95
    # [m/s] descent rate of the failsafe when the state is usable ([0, inf]; may change in flight)
    failsafe_descent_rate_m_s: 0.5
    # a state waits for the reference of step k-1 (reference_timeout_s): deterministic; false (real
    # time, set by the launcher's --mode): it takes the newest reference at once, never waiting for
    # guidance
    lockstep: true

/**/allocator:
  ros__parameters:
    use_sim_time: true
    # coquad_control (src/coquad_control/README.md).
    # 'weighted' (D = W^-1 A^T (A W^-1 A^T)^-1, any layout) or 'paper' (eq. 17 closed form, 2
    # agents on the x axis only) (may change in flight)
    mode: "weighted"
    # omega_Mxy / omega_F of eq. 17 (w_M / w_F); 0 = 2 / l^2 (equal rotor effort) (may change in
    # flight)
    moment_force_weight_ratio: 0.0
    # with motor lag: the yaw set-point that makes drag plus the rotors' spin-up reaction deliver
    # the commanded yaw moment (yaw_reaction.py) (may change in flight)
    yaw_reaction_compensation: true
    # a saturated command of a healthy vehicle: 'scaling' (yaw, then roll/pitch scaled, then
    # clipped) or 'priorities' (the constrained QP over every rotor's limits, allocation_qp.py);
    # with a fault always the QP (may change in flight)
    desaturation: "scaling"
    # residual detection and isolation of rotor faults nobody reports (fault_detection.py), from
    # coquad/state and the rotor speeds allocated; off by default: a plant unlike the believed
    # vehicle (docs/faults.md) can trip it
    faults.detect: false
    # [-] an isolated rotor that keeps less than this fraction of its thrust is taken out of the
    # allocation (its bounds zero) ([0, 0.99])
    faults.min_effectiveness: 0.2
    # [s] time constant of each of the two first-order low-pass stages of the residual ([0.001, 1])
    detector.filter_time_constant_s: 0.02
    # [s] time constant (forgetting) of the slow baseline (model error, linear in the thrust plus a
    # constant) removed from the residual ([0.1, 3600])
    detector.baseline_time_constant_s: 5.0
    # [-] thrust excitation, in weights, bounding the covariance of the baseline's constant part
    # (no wind-up in steady flight) ([0.001, inf])
    detector.baseline_thrust_excitation: 0.1
    # [s] unknown motor lag: the threshold grows by this times the rate of the normalised predicted
    # wrench ([0, 1])
    detector.lag_uncertainty_s: 0.03
    # [s] airborne time before detection starts (the baseline learns meanwhile) ([0, 600])
    detector.warmup_s: 2.0
    # [m] detection runs while the CG is this high (-z NED) or higher ([0, inf])
    detector.min_altitude_m: 0.5
    # [-] normalisation of the thrust residual, in hover thrusts of one rotor (s_F = this x M g /
    # 4N) ([1e-06, inf])
    detector.thrust_scale: 6.0
    # [-] normalisation of the moment residuals (body x, y, z), in one rotor's hover thrust times
    # the arm length (s_Mi = this x l M g / 4N) ([1e-06, inf])
    detector.moment_scale: [0.25, 0.25, 0.65]
    # [-] detection threshold on the norm of the normalised residual ([0.001, inf])
    detector.threshold: 1.6
    # [s] time the detection and the same best hypothesis must hold ([0, 1])
    detector.persistence_s: 0.04
    # [-] largest relative fit error |z - theta s| / |z| of an isolated hypothesis ([0, 1])
    detector.max_fit_error: 0.35
    # [-] the best fit error must be at most this times the second best's ([0, 1])
    detector.ambiguity_ratio: 0.7
    # [-] smallest lost thrust fraction theta an isolation accepts ([0, inf])
    detector.min_fraction: 0.5
    # [-] largest lost thrust fraction theta an isolation accepts ([0, inf])
    detector.max_fraction: 1.6

/**/recorder:
  ros__parameters:
    use_sim_time: true
    # coquad_tools (src/coquad_tools/README.md).

/**/estimator:
  ros__parameters:
    use_sim_time: true
    # coquad_estimation (src/coquad_estimation/README.md): the filter's model of the sensors;
    # --sensing sets profile.
    # mocap: motion capture + IMU; outdoor: GNSS + barometer + magnetometer + IMU; odometry: every
    # agent's own estimate (agent_j/odometry, e.g. the PX4 bridge's) (mocap / outdoor / odometry)
    profile: "mocap"
    # manifest: fuse step k once every message of the sim's coquad/sensor_step is in (lockstep,
    # deterministic); imu: once every agent's IMU of one stamp is in (hardware); odometry: once
    # every agent's odometry of one stamp is in (a lockstep plant that stamps every vehicle alike:
    # the PX4 stand-in), without an agent silent for agent_timeout_s of the others' stamps; timer:
    # at control_rate_hz on the node's clock, the newest odometry carried to now (odometry profile,
    # real vehicles) (manifest / imu / odometry / timer)
    step_source: "manifest"
    # the plant waits for every agent's command before its next step (the sim in lockstep, the PX4
    # stand-in): the odometry profile then fuses step k once the commands that answered state k - 1
    # are in, the same in every run; false (real time): with the commands that have arrived, each
    # from when it arrived if after its stamp. The launcher sets it from --mode
    lockstep: true
    # [s] how far back a delayed measurement is fused where it belongs (>= the largest latency);
    # odometry: how far back the predictor keeps the agent commands (>= latency plus one period,
    # else it carries at constant rate) ([0, 5])
    history_s: 0.3
    # [-] innovation gate: chi-square 0.999 quantile times this (0: no gate); odometry: an agent's
    # CG pose against the prediction, 6 degrees of freedom ([0, 100])
    gate_scale: 1.0
    # [-] a sensor rejected this many times in a row is accepted once without the gate (re-
    # acquisition; 0: never; the odometry profile re-acquires after agent_timeout_s instead) ([0,
    # 100000])
    gate_reset_count: 30
    # [s] an agent without an accepted position fix this long is reported lost; odometry: also how
    # long a step waits for a silent agent (step_source odometry), how far ahead of the step a
    # sample may be stamped, and how fresh the gate's prediction must be ([0.001, 100])
    agent_timeout_s: 0.1
    # [s] no accepted position fix from any agent this long: the state is degraded (position and
    # velocity published as NaN: the controller's failsafe engages); odometry: a sample stamped
    # longer before the step is left out ([0.001, 100])
    position_timeout_s: 0.25
    # [s] period of the estimator status on /diagnostics (state time) ([0.01, 3600])
    diagnostics_period_s: 0.1
    # [m] prior CG position, world NED (any: the first fixes correct it)
    initial_position_ned_m: [0.0, 0.0, 0.0]
    # [rad] prior yaw
    initial_yaw_rad: 0.0
    # [m] prior position std ([1e-06, inf])
    initial_position_std_m: 0.05
    # [m/s] prior velocity std ([1e-06, inf])
    initial_velocity_std_m_s: 0.05
    # [rad] prior roll and pitch std ([1e-06, inf])
    initial_attitude_std_rad: 0.02
    # [rad] prior yaw std ([1e-06, inf])
    initial_yaw_std_rad: 0.1
    # [rad/s/sqrt(Hz)] gyro white noise density (MEMS: 1e-4 .. 5e-4) ([1e-09, inf])
    imu.gyro_noise_density_rad_s_rthz: 0.0002
    # [rad/s] std of the initial gyro bias per axis ([1e-09, inf])
    imu.gyro_bias_std_rad_s: 0.005
    # [rad/s^2/sqrt(Hz)] gyro bias random walk density ([1e-12, inf])
    imu.gyro_bias_walk_rad_s2_rthz: 2.0e-05
    # [m/s^2/sqrt(Hz)] accelerometer white noise density (MEMS: 1e-3 .. 4e-3) ([1e-09, inf])
    imu.accel_noise_density_m_s2_rthz: 0.002
    # [m/s^2/sqrt(Hz)] process noise of the virtual CG accelerometer's model error (its neglected
    # alpha x r: fast rotations of the beam), added to the IMUs' own density (0: none; at 0 the
    # gate rejects the mocap on the 70 m set-point's transit) ([0, inf])
    imu.accel_model_noise_m_s2_rthz: 0.02
    # [m/s^2] std of the initial accelerometer bias per axis ([1e-09, inf])
    imu.accel_bias_std_m_s2: 0.05
    # [m/s^3/sqrt(Hz)] accelerometer bias random walk density ([1e-12, inf])
    imu.accel_bias_walk_m_s3_rthz: 0.0002
    # [m] motion-capture position noise per axis ([1e-09, inf])
    mocap.position_std_m: 0.0005
    # [rad] motion-capture attitude noise per axis (rotation vector, agent frame) ([1e-09, inf])
    mocap.attitude_std_rad: 0.002
    # [m] GNSS horizontal position noise per axis ([1e-06, inf])
    gnss.horizontal_std_m: 1.0
    # [m] GNSS vertical position noise ([1e-06, inf])
    gnss.vertical_std_m: 2.0
    # [m/s] GNSS velocity noise per axis ([1e-06, inf])
    gnss.velocity_std_m_s: 0.1
    # [deg] latitude of the NED origin ([-89, 89])
    gnss.origin_lat_deg: 52.0
    # [deg] longitude of the NED origin ([-180, 180])
    gnss.origin_lon_deg: 4.4
    # [m] altitude of the NED origin
    gnss.origin_alt_m: 0.0
    # [m] barometric altitude noise ([1e-06, inf])
    baro.std_m: 0.1
    # [Pa] pressure at the origin's altitude 0 (ISA) ([10000, 200000])
    baro.sea_level_pressure_pa: 101325.0
    # [T] magnetometer field noise per axis ([1e-12, inf])
    mag.noise_std_t: 3.0e-07
    # [T] Earth magnetic field, world NED (here: north, none east, down)
    mag.field_ned_t: [1.9e-05, 0.0, 4.5e-05]
    # [m] std of an agent odometry's position error per axis, where an agent's message gives none
    # (covariance <= 0) ([1e-09, inf])
    odometry.position_std_m: 0.02
    # [rad] std of the attitude error per axis (rotation vector, agent frame), where an agent's
    # message gives none (covariance <= 0) ([1e-09, inf])
    odometry.attitude_std_rad: 0.005
    # [m/s] std of the velocity error per axis, where an agent's message gives none (covariance <=
    # 0) ([1e-09, inf])
    odometry.velocity_std_m_s: 0.02
    # [rad/s] std of the body-rate error per axis, where an agent's message gives none (covariance
    # <= 0) ([1e-09, inf])
    odometry.rate_std_rad_s: 0.002

/**/viz:
  ros__parameters:
    # coquad_viz (src/coquad_viz/README.md): the live view, started by --foxglove [PORT] (it sets
    # port; --sensing sets sensing). On the wall clock (use_sim_time false): with sim time rclpy
    # would add a /clock reader, one more delivery per step for the sim.
    # address the WebSocket server binds (0.0.0.0: every interface; the view then serves anyone who
    # can reach the host)
    host: "127.0.0.1"
    # TCP port of the WebSocket server (0: any free port, logged) ([0, 65535])
    port: 8765
    # [messages] per client: the server's queue of outgoing messages; when it is full the oldest is
    # dropped for that client (a stalled client) ([1, 1e+06])
    backlog_messages: 1024
    # [s] wall period of the view's status (drop counts) on /diagnostics ([0.05, 3600])
    status_period_s: 1.0
    # the graph's sensing profile (its topics; the launcher sets it from --sensing) (ideal / mocap
    # / outdoor / odometry)
    sensing: "ideal"

# coquad: one ROS 2 parameters file for every node of the graph.
# '/**' holds what several nodes share (the vehicle description); each node has its section.
# Units are in the names; frames: world NED, body FRD. See docs/parameters.md.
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

sim:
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
    # and applies that agent's failsafe for the step (runtime-changeable)
    lockstep_timeout_s: 2.0
    # [s] time without a fresh valid command before an agent goes to its failsafe (sim time
    # of the steps in lockstep, wall time in realtime) (runtime-changeable)
    watchdog_timeout_s: 0.5
    # failsafe of a timed-out agent: hold (last valid command), level (its hover share of
    # the weight, zero moments), motors_off (zero thrust) (runtime-changeable)
    failsafe: "level"
    # [-] relative margin on the agent's thrust and moment range before a command is
    # rejected as out of range
    command_range_margin: 0.05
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

guidance:
  ros__parameters:
    use_sim_time: true
    # (guidance section: owned by coquad_guidance, see src/coquad_guidance/README.md)

controller:
  ros__parameters:
    use_sim_time: true
    # (controller section: owned by coquad_control, see src/coquad_control/README.md)

allocator:
  ros__parameters:
    use_sim_time: true
    # (allocator section: owned by coquad_control, see src/coquad_control/README.md)

recorder:
  ros__parameters:
    use_sim_time: true

# coquad_px4: one px4_bridge per agent, each in its vehicle's namespace px4_n (PX4's
# multi-vehicle convention: PX4 instance n, uXRCE-DDS namespace px4_n, MAV_SYS_ID n + 1).
# Load it after the graph's parameters file (the vehicle, '/**', comes from there):
#   --ros-args -r __ns:=/px4_1 --params-file coquad.yaml --params-file px4_bridge.yaml
# Units are in the names. src/coquad_px4/README.md documents every parameter.
/px4_1/px4_bridge:
  ros__parameters:
    # [-] this bridge serves agent_1/cmd
    agent_index: 1
    # [-] PX4's MAV_SYS_ID; 0 = agent_index + 1 = 2
    target_system: 2
    # never arm by itself: call /px4_1/px4_bridge/engage (or set arm: true, the --arm of a
    # launch script) once the graph runs and the vehicle is ready
    arm: false
    # [s] agent_1/cmd older than this stops the heartbeat; while armed: stale_action
    cmd_timeout_s: 0.1
    stale_action: "land"
    # [Hz] heartbeat and setpoint re-send rate (wall clock), >= 10
    heartbeat_rate_hz: 20.0
    # PX4's release line on this vehicle: v1.15, v1.16 or v1.17 (the topic names and message
    # versions it speaks, src/coquad_px4/README.md "PX4 release lines")
    px4_release: "v1.17"
    # CA_ROTORn_* as set in PX4 (n = 0..3 = coquad rotors 1..4). [0.0]: derived from
    # vehicle.quad. When set, the bridge refuses to start if they differ from vehicle.quad
    # by more than geometry_tolerance. Default vehicle (OS4, l = 0.23 m,
    # b Omega_max^2 = 6.338 N, d / b = 0.02396 m):
    #   PX = [-0.23, 0.0, 0.23, 0.0], PY = [0.0, 0.23, 0.0, -0.23], PZ = [0, 0, 0, 0],
    #   CT = [6.338, 6.338, 6.338, 6.338], KM = [-0.02396, 0.02396, -0.02396, 0.02396]
    ca_rotor_px_m: [-0.23, 0.0, 0.23, 0.0]
    ca_rotor_py_m: [0.0, 0.23, 0.0, -0.23]
    ca_rotor_pz_m: [0.0, 0.0, 0.0, 0.0]
    ca_rotor_ct_n: [6.338, 6.338, 6.338, 6.338]
    ca_rotor_km_m: [-0.02396, 0.02396, -0.02396, 0.02396]

/px4_2/px4_bridge:
  ros__parameters:
    agent_index: 2
    target_system: 3
    arm: false
    cmd_timeout_s: 0.1
    stale_action: "land"
    heartbeat_rate_hz: 20.0
    px4_release: "v1.17"
    ca_rotor_px_m: [-0.23, 0.0, 0.23, 0.0]
    ca_rotor_py_m: [0.0, 0.23, 0.0, -0.23]
    ca_rotor_pz_m: [0.0, 0.0, 0.0, 0.0]
    ca_rotor_ct_n: [6.338, 6.338, 6.338, 6.338]
    ca_rotor_km_m: [-0.02396, 0.02396, -0.02396, 0.02396]

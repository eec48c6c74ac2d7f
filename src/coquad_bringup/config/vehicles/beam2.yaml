# beam2: the paper's vehicle and coquad's default (what config/coquad.yaml flies without
# --vehicle): two OS4 quadrotors (0.65 kg, 25.4 N at 450 rad/s each: vehicle.quad.*, the
# parameters file's) on a 1.5 m x 5 cm x 5 cm beam of 1 kg, mounted 6 cm above its axis at
# x = +-0.5 m. Total 2.3 kg: 22.6 N, hovering at 44 % of the 50.7 N the agents can lift.
# Losing an agent is not survivable: the other one's thrust acts 0.5 m from the CG.
#
# Structure frame: origin at the payload's geometric centre, body FRD (x forward along the
# beam, y right, z down). Agents numbered from the nose (the smallest azimuth >= 0, measured
# from +x towards +y), then counter-clockwise seen from above (nose -> left -> tail ->
# right): agent 1 in front, agent 2 behind.
#
# Frame drag (vehicle.aero.frame_drag_area_m2, Cd * A per body axis): the estimate of
# coquad_model.aero: x, the two frames end-on; y, the beam's side (1.5 x 0.05 m, Cd 1.2) and
# the frames; z, the beam's top and the frames' planform.
#
# A vehicle file sets vehicle.* parameters only (the names of config/coquad.yaml); what it
# leaves out (here: the agent type vehicle.quad.*, gravity, rotor drag, air density) comes
# from the parameters file (--params), and --set still wins over it.
/**:
  ros__parameters:
    vehicle.agent_x_m: [0.5, -0.5]
    vehicle.agent_y_m: [0.0, 0.0]
    vehicle.agent_z_m: [-0.06, -0.06]
    vehicle.agent_yaw_rad: [0.0, 0.0]
    vehicle.payload.mass_kg: 1.0
    vehicle.payload.length_m: 1.5
    vehicle.payload.width_m: 0.05
    vehicle.payload.height_m: 0.05
    vehicle.payload.cg_offset_m: [0.0, 0.0, 0.0]
    vehicle.aero.frame_drag_area_m2: [0.04, 0.13, 0.17]

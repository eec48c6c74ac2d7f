# Faults: an agent or a rotor lost in flight, TLQR and PD side by side (docs/faults.md).
# square4 holds the set-point (50, 50) m at 3 m and loses agent 2 at t = 30 s, in calm air and
# in a 5 m/s wind with moderate Dryden turbulence; flies the 50 m circle and loses agent 3
# half-way; loses rotor 1 of agent 1 unannounced (only the residual detector can see it).
# hexagon6 loses two agents 5 s apart (opposite ones: two neighbours leave too little thrust,
# docs/faults.md); beam2 loses agent 1, which the other cannot carry: "uncontrollable".
# The no-fault flights of each vehicle and mission are the reference.
#   python scripts/coquad_campaign.py campaigns/faults.yaml --out runs/campaigns/faults
name: "faults"
base:
  scenario: setpoint
  vehicle: square4
  duration_s: 45
  profile: detector       # the residual detector (off by default): --profile detector
  set:
    sim:seed: 1
factors:
  controller: [tlqr, pd]
  case:
    - {name: "square4 hold", set: {}}
    - {name: "square4 hold, agent 2 lost", faults: ["at 30 s: agent 2 off"], set: {}}
    - name: "square4 hold, wind + turbulence"
      set: {"sim:wind.velocity_ned_m_s": [-5.0, 0.0, 0.0], "sim:wind.turbulence": moderate}
    - name: "square4 hold, agent 2 lost, wind + turbulence"
      faults: ["at 30 s: agent 2 off"]
      set: {"sim:wind.velocity_ned_m_s": [-5.0, 0.0, 0.0], "sim:wind.turbulence": moderate}
    - name: "square4 hold, agent 1 rotor 1 stops unannounced"
      faults: ["at 30 s: agent 1 rotor 1 stops"]
      set: {}
    - {name: "square4 circle", scenario: circle, duration_s: 110, set: {}}
    - name: "square4 circle, agent 3 lost half-way"
      scenario: circle
      duration_s: 110
      faults: ["at 55 s: agent 3 off"]
      set: {}
    - name: "hexagon6 hold, agents 1 and 4 lost 5 s apart"
      vehicle: hexagon6
      faults: ["at 30 s: agent 1 off", "at 35 s: agent 4 off"]
      set: {}
    - name: "beam2 hold, agent 1 lost"
      vehicle: beam2
      faults: ["at 30 s: agent 1 off"]
      set: {}
design: grid
paired: [controller]
repeat: 1
seed: 0
figures: false
record: true

# Health of one agent as its driver sees it: the sim from its plant (as a driver would), the
# PX4 bridge from PX4's own topics (arming state, failsafe, failure detector, ESC status).
# Published by the agent's driver on agent_j/status when anything in it changes and at the
# driver's heartbeat rate. The allocator takes an agent reported lost out of the allocation,
# and a rotor reported failed out of its agent's.
# header.stamp: the time of the observation (sim time in lockstep); header.frame_id "agent_j".
std_msgs/Header header

# [-] lockstep step of the observation (the SystemState step it belongs to).
uint64 step

uint8 HEALTH_OK = 0
# Flying with reduced capability: at least one rotor reported failed.
uint8 HEALTH_DEGRADED = 1
# Produces no controllable thrust: motors off or disarmed, or its command link lost.
uint8 HEALTH_LOST = 2
uint8 health

# Motors armed.
bool armed
# Commands reach the agent: its autopilot hears agent_j/cmd.
bool link_ok
# The agent's own autopilot failsafe is engaged.
bool failsafe
# Per rotor 1-4 (the QuadrotorSpec order), failed as the ESCs or the failure detector report
# it; false where nothing is reported (a broken propeller is not).
bool[4] rotor_failed
# Why the health is not OK, for people; empty when OK.
string reason

<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS participant profile of the coquad graph: its processes use it unless
  FASTDDS_DEFAULT_PROFILES_FILE (or FASTRTPS_DEFAULT_PROFILES_FILE) is set already
  (coquad_bringup.config.middleware_environment; scripts/env.sh).

  Three changes from Fast DDS's defaults. A participant announces itself every 1 s instead of
  every 3 s (leaseAnnouncement; the lease itself stays 20 s). A process that starts after its
  peers' first announcements were sent otherwise waits up to 3 s to be discovered
  (docs/decisions/0005-fast-dds-profile.md). A participant without this profile (a driver,
  another host) discovers and is discovered all the same.

  Every writer but the agents' reports (the per-step topics, telemetry, services)
  acknowledges in batches (docs/decisions/0017-writer-acknowledgements.md): no heartbeat
  rides on each sample (Fast DDS adds one to every sample once a writer's history is full,
  its 100 samples after 100 steps, and every reader answers it with an acknowledgement), a
  heartbeat every 20 ms while a sample is unacknowledged instead (Fast DDS: 3 s), and a
  sample sent is not resent on a request for 10 ms (Fast DDS: 0, a wake-up of the writer's
  event thread per sample and reader). A lost sample (UDP across hosts) is repaired within
  about 30 ms (Fast DDS's 3 s heartbeat would hold a lockstep step that long).

  And the agents' report writers (/agent_j/status, j = 1..16, the graph without a namespace;
  a run under a namespace or with more agents writes its own copy of this file naming its
  report topics: coquad_bringup.config.run_fastdds_profile)
  send a heartbeat every 1 ms while a report is unacknowledged (Fast DDS: 3 s): their readers
  then acknowledge a report within a few ms, which the sim waits for in lockstep before the
  state of the report's step (docs/decisions/0012-agent-status-heartbeat.md). With every
  report acknowledged no heartbeat is sent: idle, they cost nothing.
-->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <participant profile_name="coquad_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="coquad_writer" is_default_profile="true">
      <qos><disable_heartbeat_piggyback>true</disable_heartbeat_piggyback></qos>
      <times>
        <heartbeat_period><sec>0</sec><nanosec>20000000</nanosec></heartbeat_period>
        <nack_supression_duration><sec>0</sec><nanosec>10000000</nanosec></nack_supression_duration>
      </times>
    </data_writer>
    <data_writer profile_name="/agent_1/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_2/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_3/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_4/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_5/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_6/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_7/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_8/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_9/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_10/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_11/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_12/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_13/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_14/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_15/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
    <data_writer profile_name="/agent_16/status"><times><heartbeat_period><sec>0</sec><nanosec>1000000</nanosec></heartbeat_period></times></data_writer>
  </profiles>
</dds>

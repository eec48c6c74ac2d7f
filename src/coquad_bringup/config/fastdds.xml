<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS participant profile of the coquad graph: its processes use it unless
  FASTDDS_DEFAULT_PROFILES_FILE (or FASTRTPS_DEFAULT_PROFILES_FILE) is set already
  (coquad_bringup.config.middleware_environment; scripts/env.sh).

  One change from Fast DDS's defaults: a participant announces itself every 1 s instead of
  every 3 s (leaseAnnouncement; the lease itself stays 20 s). A process that starts after its
  peers' first announcements were sent otherwise waits up to 3 s to be discovered
  (docs/decisions/0005-fast-dds-profile.md). Only the timing of discovery changes:
  a participant without this profile (a driver, another host) discovers and is discovered.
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
  </profiles>
</dds>

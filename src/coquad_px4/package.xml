<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>coquad_px4</name>
  <version>0.1.0</version>
  <description>PX4 bridge per agent: the eq. 21 command of agent_j/cmd as PX4 offboard thrust
    and torque setpoints (normalised from PX4's control allocation), the offboard and arming
    sequence, a command watchdog, and PX4's odometry as REP-103 nav_msgs/Odometry.</description>
  <maintainer email="maintainers@coquad.org">coquad maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>px4_msgs</exec_depend>
  <exec_depend>coquad_interfaces</exec_depend>
  <exec_depend>coquad_model</exec_depend>
  <exec_depend>coquad_ros</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

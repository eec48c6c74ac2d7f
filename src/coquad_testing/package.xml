<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>coquad_testing</name>
  <version>0.1.0</version>
  <description>Test harness for coquad graphs: run the launcher from a test, stand-in nodes, the contract document.</description>
  <maintainer email="maintainers@coquad.org">coquad maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>coquad_interfaces</exec_depend>
  <exec_depend>coquad_model</exec_depend>
  <exec_depend>coquad_ros</exec_depend>
  <exec_depend>coquad_bringup</exec_depend>
  <exec_depend>coquad_px4</exec_depend>
  <exec_depend>px4_msgs</exec_depend>
  <exec_depend>coquad_campaign</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>coquad_tools</exec_depend>
  <exec_depend>python3-mcap</exec_depend>
  <exec_depend>python3-psutil</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

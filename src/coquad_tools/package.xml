<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>coquad_tools</name>
  <version>0.1.0</version>
  <description>The coquad flight recorder node and the offline tools: report, metrics, figures, graph inspector.</description>
  <maintainer email="maintainers@coquad.org">coquad maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>coquad_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-mcap</exec_depend>
  <exec_depend>python3-mcap-ros2-support</exec_depend>
  <exec_depend>coquad_interfaces</exec_depend>
  <exec_depend>coquad_guidance</exec_depend>
  <exec_depend>coquad_model</exec_depend>
  <test_depend>coquad_sim</test_depend>
  <test_depend>nav_msgs</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

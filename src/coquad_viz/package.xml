<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>coquad_viz</name>
  <version>0.1.0</version>
  <description>The live view: every topic of the graph, CDR as it travels, on a Foxglove WebSocket server; a Foxglove layout.</description>
  <maintainer email="maintainers@coquad.org">coquad maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>coquad_interfaces</exec_depend>
  <exec_depend>coquad_model</exec_depend>
  <exec_depend>coquad_ros</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <!-- the graph's message types, imported by name (coquad_ros.msgdefs.message_class) -->
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-foxglove-sdk-pip</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

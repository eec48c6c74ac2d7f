<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>coquad_campaign</name>
  <version>0.1.0</version>
  <description>Campaigns of coquad flights: the in-process runner (the nodes' cores with the step protocol, bit-identical to the lockstep graph), campaign files, local or Ray execution, summary and report.</description>
  <maintainer email="maintainers@coquad.org">coquad maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>coquad_model</exec_depend>
  <exec_depend>coquad_sim</exec_depend>
  <exec_depend>coquad_guidance</exec_depend>
  <exec_depend>coquad_control</exec_depend>
  <exec_depend>coquad_estimation</exec_depend>
  <exec_depend>coquad_ros</exec_depend>
  <exec_depend>coquad_interfaces</exec_depend>
  <exec_depend>coquad_tools</exec_depend>
  <exec_depend>coquad_bringup</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-mcap</exec_depend>
  <exec_depend>python3-ray-pip</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>python3-psutil</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>coquad_bringup</name>
  <version>0.1.0</version>
  <description>Brings the coquad graph up: the launcher (one process per node, OS scheduling, readiness from the contract, the monitor) and the parameters file.</description>
  <maintainer email="maintainers@coquad.org">coquad maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>coquad_interfaces</exec_depend>
  <exec_depend>coquad_model</exec_depend>
  <exec_depend>coquad_ros</exec_depend>
  <exec_depend>coquad_sim</exec_depend>
  <exec_depend>coquad_control</exec_depend>
  <exec_depend>coquad_guidance</exec_depend>
  <exec_depend>coquad_tools</exec_depend>
  <exec_depend>coquad_estimation</exec_depend>
  <exec_depend>coquad_viz</exec_depend>
  <exec_depend>coquad_px4</exec_depend>  <!-- schema_docs: the bridge's parameter table -->
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-psutil</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-scipy</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>px4_msgs</name>
  <version>3.0.0</version>
  <description>Subset of PX4's px4_msgs, byte for byte from github.com/PX4/px4_msgs:
    OffboardControlMode, VehicleThrustSetpoint, VehicleTorqueSetpoint, VehicleCommand,
    VehicleCommandAck, VehicleStatus, VehicleOdometry of tag v1.17.0 (PX4 v1.16 and v1.17 on
    the wire), and VehicleStatusV0 = VehicleStatus of tag v1.15.4 (PX4 v1.15). For building
    and testing coquad_px4 without PX4.</description>
  <maintainer email="maintainers@coquad.org">coquad maintainers</maintainer>
  <author>PX4 Development Team (message definitions)</author>
  <license>BSD-3-Clause</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>

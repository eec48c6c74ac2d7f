# px4_msgs (coquad's subset): the seven PX4 message definitions coquad_px4 uses, byte for
# byte from github.com/PX4/px4_msgs tag v1.17.0 (the wire layout of PX4 v1.16 and v1.17),
# and VehicleStatusV0, tag v1.15.4's VehicleStatus (the layout of PX4 v1.15); README.md
# lists the tag and hash of each file.
cmake_minimum_required(VERSION 3.16)
project(px4_msgs C CXX)

find_package(ament_cmake REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/OffboardControlMode.msg"
  "msg/VehicleThrustSetpoint.msg"
  "msg/VehicleTorqueSetpoint.msg"
  "msg/VehicleCommand.msg"
  "msg/VehicleCommandAck.msg"
  "msg/VehicleStatus.msg"
  "msg/VehicleStatusV0.msg"
  "msg/VehicleOdometry.msg"
  DEPENDENCIES builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

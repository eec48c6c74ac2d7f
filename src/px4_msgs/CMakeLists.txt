# px4_msgs (coquad's subset): the seven PX4 message definitions coquad_px4 uses, byte for
# byte from github.com/PX4/px4_msgs tag v1.17.0 (the wire layout of PX4 v1.16 and v1.17),
# and VehicleStatusV0, tag v1.15.4's VehicleStatus (the layout of PX4 v1.15); README.md
# lists the tag and hash of each file.
cmake_minimum_required(VERSION 3.16)
project(px4_msgs C CXX)

find_package(ament_cmake REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(rosidl_default_generators REQUIRED)

# VehicleStatusV0 travels under PX4's DDS type name of VehicleStatus (px4_msgs::msg::dds_::
# VehicleStatus_), as PX4 v1.15 publishes it: every type support generator runs through
# resource/archived_type_names.py.in, which puts that name back into the generated code.
foreach(_ts rosidl_typesupport_fastrtps_c rosidl_typesupport_fastrtps_cpp
    rosidl_typesupport_introspection_c rosidl_typesupport_introspection_cpp)
  if(DEFINED ${_ts}_BIN)
    set(GENERATOR "${${_ts}_BIN}")
    set(${_ts}_BIN "${CMAKE_CURRENT_BINARY_DIR}/${_ts}_archived_type_names.py")
    configure_file(resource/archived_type_names.py.in "${${_ts}_BIN}" @ONLY)
    message(STATUS "px4_msgs: ${_ts} through ${${_ts}_BIN}")
  endif()
endforeach()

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

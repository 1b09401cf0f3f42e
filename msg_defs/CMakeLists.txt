cmake_minimum_required(VERSION 3.8)
project(rotor_vib_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/BearingDisplacement.msg"
  "msg/DiskOrbit.msg"
  "msg/RotorStatus.msg"
  "msg/Fault.msg"
  "msg/FaultState.msg"
  "msg/SensorBatch.msg"
  "msg/SensorChannel.msg"
  "msg/Spectrum.msg"
  "msg/Orbit.msg"
  "msg/ManeuverLabel.msg"
  "srv/SetFaults.srv"
  DEPENDENCIES std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

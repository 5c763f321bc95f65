# The ROS 2 interface package snn_nav_msgs: build it in a colcon workspace
# (e.g. symlink or copy this msgs/ folder into ~/ws/src/) with
#   colcon build --packages-select snn_nav_msgs && source install/setup.bash
# then `ros2 topic echo /colour/left` etc. work against the snn-nav nodes.
# The Rust crate in this folder (Cargo.toml, src/) is ignored by colcon.
cmake_minimum_required(VERSION 3.8)
project(snn_nav_msgs)

if(CMAKE_COMPILER_IS_GNUCXX OR CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-Wall -Wextra -Wpedantic)
endif()

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ColourReading.msg"
  "msg/EpisodeEvent.msg"
  "msg/GroupWeights.msg"
  "msg/Reward.msg"
  "msg/SpikeCounts.msg"
  DEPENDENCIES builtin_interfaces std_msgs
)

ament_export_dependencies(rosidl_default_runtime)

ament_package()

<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>snn_nav_msgs</name>
  <version>0.1.0</version>
  <description>
    Messages of snn-nav, a mobile robot that learns target attraction and
    obstacle avoidance with a spiking neural network: colour-sensor readings,
    episode events, rewards, and the network's spike counts and group weights.
    Build with colcon to echo the project's topics with the ROS 2 command line
    tools (ROS 2 Jazzy or newer).
  </description>
  <maintainer email="snn-nav@users.noreply.github.com">snn-nav developers</maintainer>
  <license>Apache-2.0</license>
  <url type="repository">https://github.com/snn-nav/snn-nav</url>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>

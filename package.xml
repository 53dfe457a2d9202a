<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>transmission_sim</name>
  <version>0.1.0</version>
  <description>Transmission torsional dynamics simulator for NVH (gear rattle, clunk, shift vibration) as ROS 2 nodes, recorded to MCAP.</description>
  <maintainer email="maintainers@transmission-sim.invalid">transmission_sim maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>ament_cmake_python</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <!-- ROS packages -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>transmission_sim_msgs</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <!-- Python packages, rosdistro rosdep keys (exact versions: requirements.txt) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>mcap-ros2-support</exec_depend>
  <!-- keys rosdistro lacks, defined in tools/rosdep.yaml (README: "A ROS 2 workspace") -->
  <exec_depend>python3-dask-distributed-pip</exec_depend>
  <exec_depend>python3-foxglove-sdk-pip</exec_depend>
  <exec_depend>python3-backports-zstd-pip</exec_depend>
  <exec_depend>python3-mosqito-pip</exec_depend>
  <exec_depend>python3-pythonfmu-pip</exec_depend>
  <exec_depend>python3-pythonfmu3-pip</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-websockets</test_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>

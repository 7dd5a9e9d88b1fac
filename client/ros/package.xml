<?xml version="1.0"?>
<package format="2">
  <name>aquavis_ros_bridge</name>
  <version>@PROJECT_VERSION@</version>
  <description>
    The AquaVis planning service's ROS 1 bridge: odometry, point-cloud maps and goals in;
    perception-aware plans (nav_msgs/Path), follower waypoints (geometry_msgs/PoseArray), RViz
    markers and diagnostics out. Built and installed by the AquaVis CMake project
    (AQUAVIS_BUILD_ROS), not by catkin.
  </description>
  <maintainer email="aquavis@localhost">AquaVis</maintainer>
  <license>Proprietary</license>
  <depend>roscpp</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
</package>

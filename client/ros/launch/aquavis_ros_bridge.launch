<!-- aquavis_ros_bridge: replans through an AquaVis server and publishes the plan for the
     follower and RViz. Usage:
       roslaunch aquavis_ros_bridge aquavis_ros_bridge.launch server:=HOST:PORT
     Topics in: odom, map/obstacles, map/features, goal, map/free_space (optional: observed free
     water, for the unknown-space report; remap with the *_topic args).
     Topics out: ~plan, ~waypoints, ~markers (latched), /diagnostics.
     Every parameter and its default: client/ros/bridge_options.h; here the loop's defaults. -->
<launch>
  <arg name="server" default="127.0.0.1:50051"/>
  <arg name="frame_id" default="map"/>
  <arg name="robot" default="aqua2"/>
  <arg name="aquanav_mode" default="false"/>
  <arg name="states" default="30"/>
  <!-- below the period: a plan is back before the next is due -->
  <arg name="time_budget" default="1.5"/>
  <arg name="deadline" default="10"/>
  <arg name="period" default="2.0"/>
  <arg name="replan_distance" default="1.0"/>
  <arg name="goal_tolerance" default="0.3"/>
  <!-- a replanning loop: objectives already passed no longer pull the vehicle back -->
  <arg name="objectives_ahead_only" default="true"/>
  <arg name="frustum_range" default="1.0"/>
  <!-- seconds: odometry or a map older than this is not planned from (its publisher stopped) -->
  <arg name="max_age" default="5.0"/>
  <!-- an obstacle map of fewer points is not planned from (an empty map plans through all) -->
  <arg name="min_map_points" default="10"/>
  <arg name="diagnostics_period" default="1.0"/>
  <!-- seconds to wait for tf: inputs in another frame are transformed into frame_id -->
  <arg name="tf_timeout" default="0.2"/>
  <!-- a PlanRequest in protobuf JSON for weights, extraction, options, primitives ("": none) -->
  <arg name="request" default=""/>
  <arg name="odom_topic" default="odom"/>
  <arg name="obstacles_topic" default="map/obstacles"/>
  <arg name="features_topic" default="map/features"/>
  <arg name="goal_topic" default="goal"/>
  <arg name="free_space_topic" default="map/free_space"/>
  <!-- true: each obstacle message is one scan from the vehicle's position (a sonar sweep) -->
  <arg name="obstacles_are_scans" default="false"/>

  <node pkg="aquavis_ros_bridge" type="aquavis_ros_bridge" name="aquavis_ros_bridge"
        output="screen" required="true">
    <param name="server" value="$(arg server)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="robot" value="$(arg robot)"/>
    <param name="aquanav_mode" value="$(arg aquanav_mode)"/>
    <param name="states" value="$(arg states)"/>
    <param name="time_budget" value="$(arg time_budget)"/>
    <param name="deadline" value="$(arg deadline)"/>
    <param name="period" value="$(arg period)"/>
    <param name="replan_distance" value="$(arg replan_distance)"/>
    <param name="goal_tolerance" value="$(arg goal_tolerance)"/>
    <param name="objectives_ahead_only" value="$(arg objectives_ahead_only)"/>
    <param name="frustum_range" value="$(arg frustum_range)"/>
    <param name="max_age" value="$(arg max_age)"/>
    <param name="min_map_points" value="$(arg min_map_points)"/>
    <param name="diagnostics_period" value="$(arg diagnostics_period)"/>
    <param name="tf_timeout" value="$(arg tf_timeout)"/>
    <param name="request" value="$(arg request)"/>
    <param name="obstacles_are_scans" value="$(arg obstacles_are_scans)"/>
    <remap from="odom" to="$(arg odom_topic)"/>
    <remap from="map/obstacles" to="$(arg obstacles_topic)"/>
    <remap from="map/features" to="$(arg features_topic)"/>
    <remap from="goal" to="$(arg goal_topic)"/>
    <remap from="map/free_space" to="$(arg free_space_topic)"/>
  </node>
</launch>

<!-- usv_fusion_node with the library's YAML configuration (the same file the daemon and fuse_log read).
     roslaunch usv_fusion_ros usv_fusion.launch config:=/path/to/usv_fusion.yaml
     Topics are relative to the launch namespace; remap them to your drivers', e.g. fix:=/gps/fix. -->
<launch>
  <arg name="config" default="$(find usv_fusion_ros)/config/usv_fusion.yaml"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="map_frame" default="map"/>
  <arg name="utm_frame" default="utm"/>
  <arg name="publish_tf" default="true"/>
  <arg name="publish_map_tf" default="false"/>
  <arg name="publish_utm_tf" default="false"/>
  <arg name="frequency" default="50.0"/>
  <!-- enu (REP-103 yaw) or compass (nmea_navsat_driver's heading: compass degrees in the yaw) -->
  <arg name="heading_convention" default="enu"/>
  <arg name="use_nmea_sentence" default="false"/>
  <!-- ENU origin; empty: the config file's datum section (by default the first good fix) -->
  <arg name="datum_latitude" default=""/>
  <arg name="datum_longitude" default=""/>
  <arg name="fix" default="fix"/>
  <arg name="vel" default="vel"/>
  <arg name="heading" default="heading"/>
  <arg name="imu" default="imu/data"/>
  <arg name="nmea_sentence" default="nmea_sentence"/>
  <!-- e.g. "chrt -f 50" for real-time scheduling (README, "Real time and CPU") -->
  <arg name="launch_prefix" default=""/>
  <!-- true: a parameter error (the node exits) ends the whole roslaunch; by default only the node stops -->
  <arg name="required" default="false"/>

  <node pkg="usv_fusion_ros" type="usv_fusion_node" name="usv_fusion_node" output="screen" required="$(arg required)"
        launch-prefix="$(arg launch_prefix)">
    <rosparam command="load" file="$(arg config)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="utm_frame" value="$(arg utm_frame)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="publish_map_tf" value="$(arg publish_map_tf)"/>
    <param name="publish_utm_tf" value="$(arg publish_utm_tf)"/>
    <param name="frequency" value="$(arg frequency)"/>
    <param name="heading_convention" value="$(arg heading_convention)"/>
    <param name="use_nmea_sentence" value="$(arg use_nmea_sentence)"/>
    <param if="$(eval arg('datum_latitude') != '')" name="datum_latitude" value="$(arg datum_latitude)"/>
    <param if="$(eval arg('datum_longitude') != '')" name="datum_longitude" value="$(arg datum_longitude)"/>
    <remap from="fix" to="$(arg fix)"/>
    <remap from="vel" to="$(arg vel)"/>
    <remap from="heading" to="$(arg heading)"/>
    <remap from="imu/data" to="$(arg imu)"/>
    <remap from="nmea_sentence" to="$(arg nmea_sentence)"/>
  </node>
</launch>

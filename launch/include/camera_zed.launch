<launch>
  <!-- Included by walker_graph.launch, which passes every argument (their defaults: walker.launch). The ZED2i path (walker.launch camera:=zed): the ZED ROS wrapper v3.x with body tracking (BODY_18 skeletons
       exist in ROS 1 only with wrapper v3.x on ZED SDK 3.x), and ZedBodyInput on its objects topic ->
       body/skeleton_raw. -->
  <arg name="manager"/>
  <arg name="standalone"/>
  <arg name="base_frame"/>
  <arg name="camera_name" doc="the camera's name, as in the walker file (camera.name)"/>
  <arg name="zed_wrapper" doc="start the ZED ROS wrapper here (false: it runs elsewhere)"/>
  <arg name="zed_body_model" doc="object_detection/model: 2 HUMAN_BODY_FAST, 3 HUMAN_BODY_ACCURATE, 5 HUMAN_BODY_MEDIUM"/>
  <group if="$(arg zed_wrapper)" ns="$(arg camera_name)">
    <include file="$(find zed_wrapper)/launch/include/zed_camera.launch.xml">
      <arg name="camera_name" value="$(arg camera_name)"/>
      <arg name="camera_model" value="zed2i"/>
      <arg name="node_name" value="zed_node"/>
      <arg name="base_frame" value="$(arg base_frame)"/>
      <arg name="publish_urdf" value="false"/>  <!-- the walker's URDF has the camera's frames -->
    </include>
    <!-- body tracking, and no tf of the wrapper's own: the walker's odometry comes from the base -->
    <param name="zed_node/general/grab_frame_rate" value="30"/>  <!-- 15 by default: too slow for a turn -->
    <param name="zed_node/general/resolution" value="2"/>  <!-- HD720, the resolution that grabs at 30 Hz -->
    <param name="zed_node/sensors/publish_imu_tf" value="false"/>
    <param name="zed_node/object_detection/od_enabled" value="true"/>
    <param name="zed_node/object_detection/model" value="$(arg zed_body_model)"/>
    <param name="zed_node/object_detection/confidence_threshold" value="50"/>
    <param name="zed_node/object_detection/max_range" value="4.0"/>
    <param name="zed_node/object_detection/object_tracking_enabled" value="true"/>
    <param name="zed_node/object_detection/body_fitting" value="true"/>
    <param name="zed_node/pos_tracking/publish_tf" value="false"/>
    <param name="zed_node/pos_tracking/publish_map_tf" value="false"/>
  </group>
  <group>
    <remap from="zed/objects" to="$(arg camera_name)/zed_node/obj_det/objects"/>
    <param name="zed_body_input/base_frame" value="$(arg base_frame)"/>
    <include file="$(find fuzzy_walker)/launch/include/nodelet.launch">
      <arg name="name" value="zed_body_input"/>
      <arg name="type" value="fuzzy_walker/ZedBodyInput"/>
      <arg name="manager" value="$(arg manager)"/>
      <arg name="standalone" value="$(arg standalone)"/>
    </include>
  </group>
</launch>

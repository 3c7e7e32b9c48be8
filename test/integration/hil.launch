<launch>
  <!-- walker.launch itself (not a copy) with the hardware replaced at its real interfaces:
       - the Axia80: sim_ft_sensor at the sensor address on loopback, RDT over UDP and its calibration over HTTP;
       - the ZED: recorded-style zed_interfaces/ObjectsStamped on the wrapper's topic (camera:=zed, the wrapper
         itself off), from the zed_interfaces test fixture; or, for camera:=rgbd/webcam, the test's own images
         on camera/image, camera/depth and camera/camera_info, in the walker file's camera optical frame;
       - the Ranger: the in-process CAN wire, answered by SimRangerBase.
       For the hardware-in-the-loop test (hil.test), the left-arm test (left_arm.test) and the MediaPipe tests
       (pose_rgbd.test, pose_webcam.test). -->
  <arg name="profile" default="$(find fuzzy_walker)/config/users/user5.yaml"/>
  <arg name="camera" default="zed" doc="zed (the objects fixture), rgbd or webcam (the test publishes camera/*), or external (the test publishes body/skeleton_raw)"/>
  <arg name="rdt_port" default="49187"/>
  <arg name="http_port" default="18087"/>
  <arg name="realtime_priority" default="0"/>
  <arg name="manager_launch_prefix" default=""/>
  <node pkg="fuzzy_walker" type="sim_ft_sensor" name="sim_ft_sensor">
    <param name="rate" value="1000"/>
    <param name="records_per_packet" value="1"/>
    <param name="port" value="$(arg rdt_port)"/>
    <param name="http_port" value="$(arg http_port)"/>
  </node>
  <arg name="camera_image" value="camera/image"/>
  <arg name="camera_depth" value="camera/depth"/>
  <arg name="camera_info" value="camera/camera_info"/>
  <arg name="zed_wrapper" value="false"/>
  <arg name="ft_address" value="127.0.0.1"/>
  <arg name="ft_port" value="$(arg rdt_port)"/>
  <arg name="ft_calibration_url" value="http://127.0.0.1:$(arg http_port)/netftcalapi.xml"/>
  <arg name="base_interface" value="inproc"/>
  <include file="$(find fuzzy_walker)/launch/walker.launch" pass_all_args="true"/>
  <node pkg="nodelet" type="nodelet" name="sim_base" args="load fuzzy_walker/SimRangerBase walker_manager"/>
  <node if="$(eval camera == 'zed')" pkg="fuzzy_walker" type="zed_objects_publisher.py" name="zed_objects_publisher"/>
</launch>

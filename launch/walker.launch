<launch>
  <!-- The walker: the real hardware graph in one nodelet manager.

         roslaunch fuzzy_walker walker.launch profile:=$HOME/participants/P07.yaml

       F/T:    FtDriver reads the ATI Axia80 over RDT at ft_address (ft_source:=external: another node
               publishes ft/raw and ft/healthy instead).
       Camera: camera:=zed starts the ZED ROS wrapper v3.x with body tracking and ZedBodyInput on its objects
               topic; camera:=rgbd runs MediaPipe Pose (pose_detector) on camera_image and KeypointDepthInput
               with camera_depth and camera_info (any RGB-D driver, e.g. realsense2_camera, started by the
               lab); camera:=webcam runs pose_detector on camera_image alone, with MediaPipe's 3D world
               landmarks; camera:=external takes body/skeleton_raw from any other source; camera:=none runs
               without vision, so the safety supervisor's degraded mode (straight and slow) applies from the
               start.
       Base:   RangerBase on can_device (SocketCAN). base_interface:=inproc puts it on an in-process CAN wire
               instead, for the simulator and the hardware-in-the-loop test; base_interface:=unix on a wire to a
               simulated base in another process (the benchmark).
       Then the handle stage (ft/handle; in FtDriver's receive thread, or the HandleStage nodelet when the F/T
       data comes from elsewhere or ft_handle_in_driver:=false), SkeletonFilter, AbductionEstimator, both controllers, the SafetySupervisor (always between
       the controllers and the base), WalkerViz, robot_state_publisher with the walker's URDF, and the
       diagnostic aggregator.
       Synthetic inputs and simulated devices are never part of this file: see demo.launch. -->
  <arg name="walker" default="$(find fuzzy_walker)/config/walker/default.yaml" doc="the walker's mount file (config/walker/*.yaml)"/>
  <arg name="user" default="5" doc="paper user 1-5 (config/users/userN.yaml), when no profile is given"/>
  <arg name="profile" default="$(find fuzzy_walker)/config/users/user$(arg user).yaml" doc="the participant's profile"/>
  <arg name="side" default="" doc="override the profile's working arm (right or left); empty: the profile's side"/>
  <arg name="controller" default="fuzzy" doc="steering law at start: fuzzy or admittance (switchable live)"/>
  <arg name="camera" default="zed" doc="zed, rgbd, webcam, external or none"/>
  <arg name="camera_name" default="zed2i" doc="the camera's name, as in the walker file (camera.name)"/>
  <arg name="camera_image" default="/camera/color/image_raw" doc="camera:=rgbd/webcam: the colour image (realsense2_camera's by default)"/>
  <arg name="camera_depth" default="/camera/aligned_depth_to_color/image_raw" doc="camera:=rgbd: depth aligned to camera_image, 16UC1 [mm] or 32FC1 [m]"/>
  <arg name="camera_info" default="/camera/color/camera_info" doc="camera:=rgbd: CameraInfo of camera_image"/>
  <arg name="camera_root_frame" default="" doc="camera:=rgbd/webcam: the camera driver's root frame (x forward, z up, e.g. realsense2_camera's camera_link), put at the walker file's camera mount (camera_name_base_link) by a static transform; empty: the lab's tf provides it"/>
  <arg name="webcam_frame" default="$(arg camera_name)_left_camera_optical_frame" doc="camera:=webcam: the optical frame of the skeleton (default: the walker file's camera mount)"/>
  <arg name="pose_python" default="" doc="camera:=rgbd/webcam: the interpreter with mediapipe; empty: the project's venv (scripts/setup.sh), found by pose_detector itself, which names what to do when there is none"/>
  <arg name="pose_world_distance" default="1.0" doc="[m] camera:=webcam: the hips' assumed distance from the camera (abduction does not depend on it)"/>
  <arg name="zed_wrapper" default="true" doc="camera:=zed: start the ZED ROS wrapper here (false: it runs elsewhere)"/>
  <arg name="zed_body_model" default="2" doc="ZED object_detection/model: 2 HUMAN_BODY_FAST, 3 HUMAN_BODY_ACCURATE, 5 HUMAN_BODY_MEDIUM"/>
  <arg name="ft_source" default="driver" doc="driver (FtDriver on the Axia80) or external"/>
  <arg name="ft_address" default="192.168.1.1" doc="the Axia80's IP address"/>
  <arg name="ft_port" default="49152" doc="its RDT UDP port"/>
  <arg name="ft_calibration_url" default="http://$(arg ft_address)/netftcalapi.xml"/>
  <arg name="ft_mode" default="realtime" doc="RDT streaming: realtime (0x0002) or buffered (0x0003)"/>
  <arg name="ft_handle_in_driver" default="true" doc="with ft_source:=driver: the handle stage runs in FtDriver's receive thread (no HandleStage nodelet, one hop less); false: HandleStage on ft/raw"/>
  <arg name="ft_coalesce" default="true" doc="with the handle stage in FtDriver's thread: it reads the socket about four times per ft/handle window instead of once per datagram (FtDriver ~coalesce; off under a simulated clock)"/>
  <arg name="ft_handle_rate" default="100" doc="[Hz] ft/handle rate: 30-2000 as the mean of the samples in between (the handle stage's ~handle_rate; 100 by default: the controllers step at 50 Hz), or 0 every F/T sample"/>
  <arg name="base_interface" default="socketcan" doc="socketcan (the real base on can_device), inproc (simulator, hardware-in-the-loop test) or unix (simulated base in another process, bench/)"/>
  <arg name="can_device" default="can0" doc="SocketCAN interface of the Ranger Mini V3"/>
  <arg name="unix_wire" default="ranger" doc="with base_interface:=unix: the wire's name, the same as the simulated base's ~unix_wire"/>
  <arg name="rviz" default="false"/>
  <arg name="manager" default="walker_manager"/>
  <arg name="standalone" default="false" doc="true: every nodelet in a process of its own (for comparison, bench/); ranger_base stays in the manager"/>
  <arg name="control_thread" default="fw_control" doc="the one thread in the manager that the controllers, the supervisor and the base's command input run on (a command goes on without a thread wake-up); empty: a thread of its own for each (bench/)"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="safety_ceiling" default="" doc="YAML of Safety.cfg keys: how far live reconfiguration may loosen each limit (config/safety/ceiling_example.yaml); empty: the limits at launch are the ceiling"/>
  <arg name="realtime_priority" default="0" doc="SCHED_FIFO priority (1-98) of the nodelet manager (the F/T receive thread one above); 0: normal scheduling"/>
  <arg name="manager_launch_prefix" default="" doc="launch-prefix of the nodelet manager (gdb, valgrind; the clock-step test's clock shift)"/>
  <arg name="sim_clock" default="false" doc="only sim_trial.launch sets it: the graph on a simulated clock (/use_sim_time). ranger_base on SocketCAN and ft_driver on a real address refuse to start under it"/>
  <arg name="realtime_prefix" value="$(find fuzzy_walker)/scripts/realtime_exec $(arg realtime_priority)"/>

  <!-- The real walker runs on real clocks: a simulation or `rosbag play clock:=true` on the same master may have
       left /use_sim_time true, and a watchdog on a clock that can stop is none. -->
  <param name="/use_sim_time" value="$(arg sim_clock)"/>

  <!-- the walker file (for tools such as preflight) and the participant's profile: its side is the one every
       nodelet reads (profile/side) -->
  <rosparam command="load" file="$(arg walker)" ns="walker"/>
  <param name="walker/camera_mode" value="$(arg camera)"/>
  <rosparam command="load" file="$(arg profile)" ns="profile"/>
  <param if="$(eval side != '')" name="profile/side" value="$(arg side)"/>

  <!-- the walker as a robot model: every mount (F/T sensor, grips, camera) comes from the walker file -->
  <param name="robot_description" command="xacro '$(find fuzzy_walker)/urdf/walker.urdf.xacro' walker:=$(arg walker)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="walker_state_publisher"/>

  <!-- required: a manager that dies takes the launch down with it (its last frames stop; the base's own command
       timeout, measured by base_timeout_check, stops the wheels) instead of leaving a graph that looks alive -->
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="true"
        launch-prefix="$(eval (realtime_prefix + ' ' if int(realtime_priority) > 0 else '') + manager_launch_prefix)">
    <param name="num_worker_threads" value="2"/>
  </node>

  <!-- F/T -->
  <include if="$(eval ft_source == 'driver')" file="$(find fuzzy_walker)/launch/ft_driver.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="address" value="$(arg ft_address)"/>
    <arg name="port" value="$(arg ft_port)"/>
    <arg name="calibration_url" value="$(arg ft_calibration_url)"/>
    <arg name="mode" value="$(arg ft_mode)"/>
    <arg name="realtime_priority" value="$(eval int(realtime_priority) + 1 if int(realtime_priority) > 0 else 0)"/>
    <arg name="handle_stage" value="$(arg ft_handle_in_driver)"/>
    <arg name="coalesce" value="$(arg ft_coalesce)"/>
  </include>
  <include file="$(find fuzzy_walker)/launch/handle_stage.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="handle_rate" value="$(arg ft_handle_rate)"/>
    <arg name="in_driver" value="$(eval ft_source == 'driver' and ft_handle_in_driver)"/>
  </include>

  <!-- camera -->
  <group if="$(eval camera == 'zed' and zed_wrapper)" ns="$(arg camera_name)">
    <include file="$(find zed_wrapper)/launch/include/zed_camera.launch.xml">
      <arg name="camera_name" value="$(arg camera_name)"/>
      <arg name="camera_model" value="zed2i"/>
      <arg name="node_name" value="zed_node"/>
      <arg name="base_frame" value="$(arg base_frame)"/>
      <arg name="publish_urdf" value="false"/>  <!-- the walker's URDF has the camera's frames -->
    </include>
    <!-- body tracking (BODY_18 skeletons exist only in wrapper v3.x), and no tf of the wrapper's own: the
         walker's odometry comes from the base -->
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
  <node if="$(eval camera == 'zed')" pkg="nodelet" type="nodelet" name="zed_body_input"
        args="$(eval ('standalone ' if standalone else 'load ') + 'fuzzy_walker/ZedBodyInput' + ('' if standalone else ' ' + manager))" output="screen">
    <remap from="zed/objects" to="$(arg camera_name)/zed_node/obj_det/objects"/>
    <param name="base_frame" value="$(arg base_frame)"/>
  </node>
  <node if="$(eval camera in ('rgbd', 'webcam') and camera_root_frame != '')" pkg="tf2_ros" type="static_transform_publisher"
        name="camera_mount_tf" args="0 0 0 0 0 0 $(arg camera_name)_base_link $(arg camera_root_frame)"/>
  <include if="$(eval camera in ('rgbd', 'webcam'))" file="$(find fuzzy_walker)/launch/pose_detector.launch">
    <arg name="mode" value="$(eval 'keypoints' if camera == 'rgbd' else 'world')"/>
    <arg name="image" value="$(arg camera_image)"/>
    <arg name="python" value="$(arg pose_python)"/>
    <arg name="world_distance" value="$(arg pose_world_distance)"/>
    <arg name="frame_id" value="$(eval webcam_frame if camera == 'webcam' else '')"/>
  </include>
  <node if="$(eval camera == 'rgbd')" pkg="nodelet" type="nodelet" name="keypoint_depth_input"
        args="$(eval ('standalone ' if standalone else 'load ') + 'fuzzy_walker/KeypointDepthInput' + ('' if standalone else ' ' + manager))" output="screen">
    <remap from="camera/depth" to="$(arg camera_depth)"/>
    <remap from="camera/camera_info" to="$(arg camera_info)"/>
  </node>
  <include if="$(eval camera != 'none')" file="$(find fuzzy_walker)/launch/skeleton_filter.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
  </include>
  <include if="$(eval camera != 'none')" file="$(find fuzzy_walker)/launch/abduction_estimator.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
  </include>

  <!-- controllers, safety, base -->
  <include file="$(find fuzzy_walker)/launch/admittance_controller.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="control_thread" value="$(arg control_thread)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
  </include>
  <include file="$(find fuzzy_walker)/launch/fuzzy_controller.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="control_thread" value="$(arg control_thread)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="controller" value="$(arg controller)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
  </include>
  <include file="$(find fuzzy_walker)/launch/safety_supervisor.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="control_thread" value="$(arg control_thread)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="ceiling" value="$(arg safety_ceiling)"/>
    <arg name="base_link" value="$(eval ('socketcan:' + can_device) if base_interface == 'socketcan' else (('unix:' + unix_wire) if base_interface == 'unix' else 'inproc:ranger'))"/>
  </include>
  <include file="$(find fuzzy_walker)/launch/ranger_base.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="control_thread" value="$(arg control_thread)"/>
    <arg name="interface" value="$(arg base_interface)"/>
    <arg name="can_device" value="$(arg can_device)"/>
    <arg name="unix_wire" value="$(arg unix_wire)"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="commander" value="$(eval '/safety_supervisor' if standalone else '/' + manager)"/>
  </include>

  <!-- what the lab watches: rviz markers, and one diagnostics tree (Sensors / Camera / Base / Control / Safety) -->
  <include file="$(find fuzzy_walker)/launch/walker_viz.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
  </include>
  <node pkg="diagnostic_aggregator" type="aggregator_node" name="diagnostic_aggregator">
    <rosparam command="load" file="$(find fuzzy_walker)/config/diagnostics.yaml"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find fuzzy_walker)/rviz/walker.rviz"/>
</launch>

<launch>
  <!-- The walker's graph, for walker.launch (which passes its own arguments on: pass_all_args) and the files
       that run it on simulated hardware (demo.launch, sim_trial.launch, the rostests' hil.launch, the bench),
       which set the knobs below through walker.launch. Not for running by itself: the product's choices have
       their one default in walker.launch. -->
  <!-- the product's choices: see walker.launch -->
  <arg name="walker" doc="the walker's mount file (config/walker/*.yaml)"/>
  <arg name="user" doc="paper user 1-5 (config/users/userN.yaml), when no profile is given"/>
  <arg name="profile" doc="the participant's profile"/>
  <arg name="side" doc="override the profile's working arm (right or left); empty: the profile's side"/>
  <arg name="controller" doc="steering law at start: fuzzy or admittance (switchable live)"/>
  <arg name="camera" doc="zed, rgbd, webcam, external or none"/>
  <arg name="camera_name" doc="the camera's name, as in the walker file (camera.name)"/>
  <arg name="camera_image" doc="camera:=rgbd/webcam: the colour image (realsense2_camera's by default)"/>
  <arg name="camera_depth" doc="camera:=rgbd: depth aligned to camera_image, 16UC1 [mm] or 32FC1 [m]"/>
  <arg name="camera_info" doc="camera:=rgbd: CameraInfo of camera_image"/>
  <arg name="camera_root_frame" doc="camera:=rgbd/webcam: the camera driver's root frame (x forward, z up, e.g. realsense2_camera's camera_link), put at the walker file's camera mount (camera_name_base_link) by a static transform; empty: the lab's tf provides it"/>
  <arg name="webcam_frame" doc="camera:=webcam: the optical frame of the skeleton (default: the walker file's camera mount)"/>
  <arg name="pose_python" doc="camera:=rgbd/webcam: the interpreter with mediapipe; empty: the project's venv (scripts/setup.sh), found by pose_detector itself, which names what to do when there is none"/>
  <arg name="pose_world_distance" doc="[m] camera:=webcam: the hips' assumed distance from the camera (abduction does not depend on it)"/>
  <arg name="zed_wrapper" doc="camera:=zed: start the ZED ROS wrapper here (false: it runs elsewhere)"/>
  <arg name="zed_body_model" doc="ZED object_detection/model: 2 HUMAN_BODY_FAST, 3 HUMAN_BODY_ACCURATE, 5 HUMAN_BODY_MEDIUM"/>
  <arg name="ft_address" doc="the Axia80's IP address"/>
  <arg name="ft_port" doc="its RDT UDP port"/>
  <arg name="ft_calibration_url"/>
  <arg name="ft_mode" doc="RDT streaming: realtime (0x0002) or buffered (0x0003)"/>
  <arg name="ft_handle_rate" doc="[Hz] ft/handle rate: 30-2000 as the mean of the samples in between (the handle stage's ~handle_rate; 100 by default: the controllers step at 50 Hz), or 0 every F/T sample"/>
  <arg name="can_device" doc="SocketCAN interface of the Ranger Mini V3"/>
  <arg name="rviz"/>
  <arg name="base_frame"/>
  <arg name="safety_ceiling" doc="YAML of Safety.cfg keys: how far live reconfiguration may loosen each limit (config/safety/ceiling_example.yaml); empty: the limits at launch are the ceiling"/>
  <arg name="realtime_priority" doc="SCHED_FIFO priority (1-98) of the nodelet manager (the F/T receive thread one above); 0: normal scheduling"/>

  <!-- knobs of the simulators, the tests and the bench (not a lab's choices) -->
  <arg name="ft_source" default="driver" doc="driver (FtDriver on the Axia80) or external"/>
  <arg name="ft_handle_in_driver" default="true" doc="with ft_source:=driver: the handle stage runs in FtDriver's receive thread (no HandleStage nodelet, one hop less); false: HandleStage on ft/raw"/>
  <arg name="ft_coalesce" default="true" doc="with the handle stage in FtDriver's thread: it reads the socket about four times per ft/handle window instead of once per datagram (FtDriver ~coalesce; off under a simulated clock)"/>
  <arg name="base_interface" default="socketcan" doc="socketcan (the real base on can_device), inproc (simulator, hardware-in-the-loop test) or unix (simulated base in another process, bench/)"/>
  <arg name="unix_wire" default="ranger" doc="with base_interface:=unix: the wire's name, the same as the simulated base's ~unix_wire"/>
  <arg name="manager" default="walker_manager"/>
  <arg name="standalone" default="false" doc="true: every nodelet in a process of its own (for comparison, bench/); ranger_base stays in the manager"/>
  <arg name="control_thread" default="fw_control" doc="the one thread in the manager that the controllers, the supervisor and the base's command input run on (a command goes on without a thread wake-up); empty: a thread of its own for each (bench/)"/>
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
  <!-- the same ceiling file bounds the contact test's live changes (its Handle.cfg keys; the others are ignored) -->
  <rosparam if="$(eval safety_ceiling != '')" command="load" file="$(arg safety_ceiling)" ns="handle_stage/ceiling"/>

  <!-- camera: each path an include of its own; every path ends in body/skeleton_raw -->
  <include if="$(eval camera == 'zed')" file="$(find fuzzy_walker)/launch/include/camera_zed.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="camera_name" value="$(arg camera_name)"/>
    <arg name="zed_wrapper" value="$(arg zed_wrapper)"/>
    <arg name="zed_body_model" value="$(arg zed_body_model)"/>
  </include>
  <include if="$(eval camera == 'rgbd')" file="$(find fuzzy_walker)/launch/include/camera_rgbd.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="camera_name" value="$(arg camera_name)"/>
    <arg name="camera_image" value="$(arg camera_image)"/>
    <arg name="camera_depth" value="$(arg camera_depth)"/>
    <arg name="camera_info" value="$(arg camera_info)"/>
    <arg name="camera_root_frame" value="$(arg camera_root_frame)"/>
    <arg name="pose_python" value="$(arg pose_python)"/>
  </include>
  <include if="$(eval camera == 'webcam')" file="$(find fuzzy_walker)/launch/include/camera_webcam.launch">
    <arg name="camera_name" value="$(arg camera_name)"/>
    <arg name="camera_image" value="$(arg camera_image)"/>
    <arg name="camera_root_frame" value="$(arg camera_root_frame)"/>
    <arg name="webcam_frame" value="$(arg webcam_frame)"/>
    <arg name="pose_python" value="$(arg pose_python)"/>
    <arg name="pose_world_distance" value="$(arg pose_world_distance)"/>
  </include>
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

<launch>
  <!-- The walker: the real hardware graph in one nodelet manager.

         roslaunch fuzzy_walker walker.launch profile:=$HOME/participants/P07.yaml

       F/T:    FtDriver reads the ATI Axia80 over RDT at ft_address, with the handle stage in its receive thread.
       Camera: camera:=zed (the ZED ROS wrapper v3.x with body tracking, camera_zed.launch), rgbd (MediaPipe Pose on
               an RGB-D camera's colour image with its aligned depth, camera_rgbd.launch), webcam (MediaPipe's 3D
               world landmarks from a plain camera, camera_webcam.launch), external (another node publishes
               body/skeleton_raw) or none (no vision: the supervisor's straight-and-slow mode from the start).
       Base:   RangerBase on can_device (SocketCAN), its commands only from the safety supervisor.
       Then the skeleton filter, the abduction estimator, both controllers, the safety supervisor (always between
       the controllers and the base; the walker starts disarmed: rosrun fuzzy_walker arm), the rviz markers, the
       robot model from the walker file, and the diagnostic aggregator: include/walker_graph.launch.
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
  <arg name="ft_address" default="192.168.1.1" doc="the Axia80's IP address"/>
  <arg name="ft_port" default="49152" doc="its RDT UDP port"/>
  <arg name="ft_calibration_url" default="http://$(arg ft_address)/netftcalapi.xml"/>
  <arg name="ft_mode" default="realtime" doc="RDT streaming: realtime (0x0002) or buffered (0x0003)"/>
  <arg name="ft_handle_rate" default="100" doc="[Hz] ft/handle rate: 30-2000 as the mean of the samples in between (the handle stage's ~handle_rate; 100 by default: the controllers step at 50 Hz), or 0 every F/T sample"/>
  <arg name="can_device" default="can0" doc="SocketCAN interface of the Ranger Mini V3"/>
  <arg name="rviz" default="false"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="safety_ceiling" default="" doc="YAML of Safety.cfg keys: how far live reconfiguration may loosen each limit (config/safety/ceiling_example.yaml); empty: the limits at launch are the ceiling"/>
  <arg name="realtime_priority" default="0" doc="SCHED_FIFO priority (1-98) of the nodelet manager (the F/T receive thread one above); 0: normal scheduling"/>

  <include file="$(find fuzzy_walker)/launch/include/walker_graph.launch" pass_all_args="true"/>
</launch>

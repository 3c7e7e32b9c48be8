<launch>
  <!-- Included by walker_graph.launch, which passes every argument (their defaults: walker.launch). The webcam path (walker.launch camera:=webcam): MediaPipe Pose's 3D world landmarks from a plain camera's
       image (pose_detector, world) -> body/skeleton_raw. Less certain front to back than a depth camera: calibrate
       a participant in the mode they walk with (doc/keypoints.md). -->
  <arg name="camera_name" doc="the camera mount's name in the walker file (camera.name)"/>
  <arg name="camera_image" doc="the colour image"/>
  <arg name="camera_root_frame" doc="the camera driver's root frame (x forward, z up), put at the walker file's camera mount; empty: the lab's tf provides it"/>
  <arg name="webcam_frame" doc="the optical frame of the skeleton (default: the walker file's camera mount)"/>
  <arg name="pose_python" doc="the interpreter with mediapipe; empty: the project's venv"/>
  <arg name="pose_world_distance" doc="[m] the hips' assumed distance from the camera (the abduction does not depend on it)"/>
  <node if="$(eval camera_root_frame != '')" pkg="tf2_ros" type="static_transform_publisher" name="camera_mount_tf"
        args="0 0 0 0 0 0 $(arg camera_name)_base_link $(arg camera_root_frame)"/>
  <include file="$(find fuzzy_walker)/launch/pose_detector.launch">
    <arg name="mode" value="world"/>
    <arg name="image" value="$(arg camera_image)"/>
    <arg name="python" value="$(arg pose_python)"/>
    <arg name="world_distance" value="$(arg pose_world_distance)"/>
    <arg name="frame_id" value="$(arg webcam_frame)"/>
  </include>
</launch>

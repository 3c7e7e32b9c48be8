<launch>
  <!-- Included by walker_graph.launch, which passes every argument (their defaults: walker.launch). The RGB-D path (walker.launch camera:=rgbd): MediaPipe Pose (pose_detector, keypoints) on any RGB-D camera's
       colour image, and KeypointDepthInput deprojecting its keypoints with the aligned depth -> body/skeleton_raw.
       The camera's own driver is the lab's (e.g. roslaunch realsense2_camera rs_camera.launch align_depth:=true). -->
  <arg name="manager"/>
  <arg name="standalone"/>
  <arg name="camera_name" doc="the camera mount's name in the walker file (camera.name)"/>
  <arg name="camera_image" doc="the colour image (realsense2_camera's by default)"/>
  <arg name="camera_depth" doc="depth aligned to camera_image, 16UC1 [mm] or 32FC1 [m]"/>
  <arg name="camera_info" doc="CameraInfo of camera_image"/>
  <arg name="camera_root_frame" doc="the camera driver's root frame (x forward, z up), put at the walker file's camera mount; empty: the lab's tf provides it"/>
  <arg name="pose_python" doc="the interpreter with mediapipe; empty: the project's venv"/>
  <node if="$(eval camera_root_frame != '')" pkg="tf2_ros" type="static_transform_publisher" name="camera_mount_tf"
        args="0 0 0 0 0 0 $(arg camera_name)_base_link $(arg camera_root_frame)"/>
  <include file="$(find fuzzy_walker)/launch/pose_detector.launch">
    <arg name="mode" value="keypoints"/>
    <arg name="image" value="$(arg camera_image)"/>
    <arg name="python" value="$(arg pose_python)"/>
  </include>
  <group>
    <remap from="camera/depth" to="$(arg camera_depth)"/>
    <remap from="camera/camera_info" to="$(arg camera_info)"/>
    <include file="$(find fuzzy_walker)/launch/include/nodelet.launch">
      <arg name="name" value="keypoint_depth_input"/>
      <arg name="type" value="fuzzy_walker/KeypointDepthInput"/>
      <arg name="manager" value="$(arg manager)"/>
      <arg name="standalone" value="$(arg standalone)"/>
    </include>
  </group>
</launch>

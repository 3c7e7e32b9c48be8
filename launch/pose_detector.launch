<launch>
  <!-- MediaPipe Pose as the body keypoint source (a Python node, not a nodelet: MediaPipe is a Python package).
       mode keypoints: camera/image -> body/keypoints_2d (BODY_18), for KeypointDepthInput and a depth camera;
       mode world: camera/image -> body/skeleton_raw from MediaPipe's metric world landmarks (a plain webcam).
       It needs the mediapipe package: scripts/setup.sh puts it in the project's venv, which the node finds and
       runs itself with (scripts/pose_detector); python:=<interpreter> names another one. -->
  <arg name="mode" default="keypoints" doc="keypoints (2D, for an aligned depth image) or world (3D from the image alone)"/>
  <arg name="image" default="camera/image" doc="the colour image topic (any encoding cv_bridge converts to rgb8)"/>
  <arg name="python" default="" doc="the interpreter that has mediapipe; empty: the project's venv (found by the node itself)"/>
  <arg name="model_complexity" default="1" doc="MediaPipe Pose model: only the ones the wheel ships (1, pose_landmark_full); others are refused, never downloaded"/>
  <arg name="min_visibility" default="0.5" doc="[0-1] a landmark less visible than this is not detected"/>
  <arg name="world_distance" default="1.5" doc="[m] mode world: where the hips' midpoint is placed along the optical axis"/>
  <arg name="frame_id" default="" doc="mode world: the optical frame of the skeleton (empty: the image's frame_id)"/>
  <node pkg="fuzzy_walker" type="pose_detector" name="pose_detector" launch-prefix="$(arg python)" output="screen" required="false">
    <remap from="camera/image" to="$(arg image)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="model_complexity" value="$(arg model_complexity)"/>
    <param name="min_visibility" value="$(arg min_visibility)"/>
    <param name="world_distance" value="$(arg world_distance)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>
</launch>

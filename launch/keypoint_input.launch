<launch>
  <!-- Loads fuzzy_walker/KeypointInput into an existing nodelet manager. -->
  <arg name="manager" default="walker_manager" doc="name of the nodelet manager to load into"/>
  <arg name="base_frame" default="base_link"/>
  <node pkg="nodelet" type="nodelet" name="keypoint_input" args="load fuzzy_walker/KeypointInput $(arg manager)" output="screen">
    <param name="base_frame" value="$(arg base_frame)"/>
  </node>
</launch>

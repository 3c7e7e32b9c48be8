<launch>
  <!-- Loads fuzzy_walker/AbductionEstimator into an existing nodelet manager. -->
  <arg name="manager" default="walker_manager" doc="name of the nodelet manager to load into"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="side" default="right" doc="working arm: right or left"/>
  <node pkg="nodelet" type="nodelet" name="abduction_estimator" args="load fuzzy_walker/AbductionEstimator $(arg manager)" output="screen">
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="side" value="$(arg side)"/>
  </node>
</launch>

<launch>
  <!-- The whole fuzzy_walker graph in one nodelet manager.
       roslaunch fuzzy_walker walker.launch user:=5 side:=right controller:=fuzzy rviz:=true inputs:=synthetic -->
  <arg name="user" default="5" doc="paper user 1-5 (config/users/userN.yaml)"/>
  <arg name="profile" default="$(find fuzzy_walker)/config/users/user$(arg user).yaml"/>
  <arg name="side" default="right" doc="working arm: right or left"/>
  <arg name="controller" default="fuzzy" doc="fuzzy or admittance, switchable live"/>
  <arg name="rviz" default="false"/>
  <arg name="inputs" default="synthetic" doc="synthetic (bundled inputs, no hardware) or external (drivers publish ft/raw and body/skeleton_raw)"/>
  <arg name="scenario" default="straight" doc="synthetic intent: left, straight, right or idle"/>
  <arg name="base" default="sim" doc="sim (simulated Ranger on an in-process CAN wire), can (the real base on can_device) or none"/>
  <arg name="can_device" default="can0"/>
  <arg name="safety" default="true" doc="the safety supervisor between the controllers and the base (cmd/vel to cmd/safe)"/>
  <arg name="manager" default="walker_manager"/>
  <arg name="standalone" default="false" doc="true: every nodelet in a process of its own (nodelet standalone), for comparison; ranger_base and the simulated base still share the manager, as the in-process CAN wire needs one process"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="ft_frame" default="ft_sensor"/>
  <arg name="camera_frame" default="zed2i_left_camera_frame"/>
  <!-- F/T sensor under the handles; the paper reads the sensor's own axes, so the default mount is axis-aligned -->
  <arg name="ft_xyz" default="-0.25 0.0 0.95"/>
  <arg name="ft_rpy" default="0 0 0"/>
  <!-- ZED2i at 1.1 m facing the user (who walks behind the walker): yaw pi -->
  <arg name="camera_xyz" default="0.05 0.0 1.10"/>
  <arg name="camera_rpy" default="3.14159265 0 0"/>

  <node pkg="tf2_ros" type="static_transform_publisher" name="ft_sensor_tf" args="$(arg ft_xyz) $(arg ft_rpy) $(arg base_frame) $(arg ft_frame)"/>
  <node pkg="tf2_ros" type="static_transform_publisher" name="camera_tf" args="$(arg camera_xyz) $(arg camera_rpy) $(arg base_frame) $(arg camera_frame)"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <param name="num_worker_threads" value="2"/>
  </node>

  <include file="$(find fuzzy_walker)/launch/ft_input.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
  </include>
  <include file="$(find fuzzy_walker)/launch/keypoint_input.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
  </include>
  <include file="$(find fuzzy_walker)/launch/abduction_estimator.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="side" value="$(arg side)"/>
  </include>
  <include file="$(find fuzzy_walker)/launch/admittance_controller.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
  </include>
  <include file="$(find fuzzy_walker)/launch/fuzzy_controller.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="side" value="$(arg side)"/>
    <arg name="controller" value="$(arg controller)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
  </include>
  <include file="$(find fuzzy_walker)/launch/walker_viz.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
  </include>

  <include if="$(eval base != 'none')" file="$(find fuzzy_walker)/launch/ranger_base.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="interface" value="$(eval 'socketcan' if base == 'can' else 'inproc')"/>
    <arg name="can_device" value="$(arg can_device)"/>
    <arg name="cmd_topic" value="$(eval 'cmd/safe' if safety else 'cmd/vel')"/>
  </include>
  <include if="$(arg safety)" file="$(find fuzzy_walker)/launch/safety_supervisor.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="require_base" value="$(eval base != 'none')"/>
  </include>
  <node if="$(eval base == 'sim')" pkg="nodelet" type="nodelet" name="sim_base" args="load fuzzy_walker/SimRangerBase $(arg manager)"/>

  <node if="$(eval inputs == 'synthetic')" pkg="fuzzy_walker" type="synthetic_inputs" name="synthetic_inputs" output="screen">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="ft_frame" value="$(arg ft_frame)"/>
    <param name="camera_frame" value="$(arg camera_frame)"/>
    <rosparam command="load" file="$(arg profile)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find fuzzy_walker)/rviz/walker.rviz"/>
</launch>

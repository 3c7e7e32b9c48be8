<launch>
  <!-- The demo: the walker graph with synthetic inputs and the simulated base, no hardware.

         roslaunch fuzzy_walker demo.launch scenario:=left rviz:=true

       walker.launch runs with its F/T driver and camera replaced by synthetic_inputs (a steady push and a
       BODY_18 skeleton for the scenario's intent, in the profile's working arm) and its base on an in-process
       CAN wire to SimRangerBase. The demo can never drive the real base: it has no CAN option (base:= anything
       but sim is refused here), and at run time synthetic_inputs stops, and a real RangerBase refuses to
       move, as soon as either sees the other on the same ROS master. -->
  <arg name="base" default="sim" doc="only sim: the demo drives the simulated base, never the real one"/>
  <arg name="refused" value="$(eval 'no' if base == 'sim' else int('REFUSED: demo.launch drives only the simulated base, never the real one. On the walker use walker.launch, which has no synthetic inputs.'))"/>
  <arg name="walker" default="$(find fuzzy_walker)/config/walker/default.yaml"/>
  <arg name="user" default="5" doc="paper user 1-5 (config/users/userN.yaml)"/>
  <arg name="profile" default="$(find fuzzy_walker)/config/users/user$(arg user).yaml"/>
  <arg name="side" default="" doc="override the profile's working arm (right or left)"/>
  <arg name="controller" default="fuzzy" doc="fuzzy or admittance, switchable live"/>
  <arg name="scenario" default="straight" doc="synthetic intent: left, straight, right or idle"/>
  <arg name="rviz" default="false"/>
  <arg name="manager" default="walker_manager"/>
  <arg name="standalone" default="false"/>
  <arg name="safety_ceiling" default="" doc="as walker.launch's: a YAML capping what reconfigure may loosen"/>

  <arg name="ft_source" value="external"/>
  <arg name="camera" value="external"/>
  <arg name="base_interface" value="inproc"/>
  <include file="$(find fuzzy_walker)/launch/walker.launch" pass_all_args="true"/>
  <node pkg="nodelet" type="nodelet" name="sim_base" args="load fuzzy_walker/SimRangerBase $(arg manager)"/>
  <node pkg="fuzzy_walker" type="synthetic_inputs" name="synthetic_inputs" output="screen">
    <param name="scenario" value="$(arg scenario)"/>
    <rosparam command="load" file="$(arg profile)"/>
  </node>
</launch>

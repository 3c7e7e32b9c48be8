<launch>
  <!-- The handle stage (handle_stage): the HandleStage nodelet on ft/raw, or, with in_driver, only its parameters, for
       FtDriver ~handle_stage, which runs the stage in its receive thread under the same name. -->
  <arg name="manager" default="walker_manager" doc="name of the nodelet manager to load into"/>
  <arg name="standalone" default="false" doc="true: run in a process of its own (nodelet standalone) instead of in the manager"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="force_axis" default="x" doc="walker-frame axis of the push force: x, y or z"/>
  <arg name="force_sign" default="1.0" doc="+1 or -1"/>
  <arg name="torque_axis" default="z" doc="walker-frame axis of the steering torque: x, y or z"/>
  <arg name="torque_sign" default="1.0" doc="+1 or -1 (positive must mean counter-clockwise)"/>
  <arg name="handle_rate" default="0" doc="[Hz] ft/handle rate: 0 every sample, or 30-2000 as the mean of the samples in between"/>
  <arg name="in_driver" default="false" doc="true: FtDriver runs the stage (~handle_stage); no HandleStage nodelet"/>
  <include unless="$(arg in_driver)" file="$(find fuzzy_walker)/launch/include/nodelet.launch">
    <arg name="name" value="handle_stage"/>
    <arg name="type" value="fuzzy_walker/HandleStage"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
  </include>
  <group ns="handle_stage">  <!-- the stage's parameters, wherever it runs -->
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="force_axis" value="$(arg force_axis)"/>
    <param name="force_sign" value="$(arg force_sign)"/>
    <param name="torque_axis" value="$(arg torque_axis)"/>
    <param name="torque_sign" value="$(arg torque_sign)"/>
    <param name="handle_rate" value="$(arg handle_rate)"/>
  </group>
</launch>

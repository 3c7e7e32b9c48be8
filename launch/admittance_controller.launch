<launch>
  <!-- Loads fuzzy_walker/AdmittanceController into an existing nodelet manager. -->
  <arg name="manager" default="walker_manager" doc="name of the nodelet manager to load into"/>
  <arg name="standalone" default="false" doc="true: run in a process of its own (nodelet standalone) instead of in the manager"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="control_thread" default="fw_control" doc="the thread its control callbacks run on (~control_thread): nodelets in one manager with the same name share it, so a command goes on without a thread wake-up; empty: a thread of its own"/>
  <group ns="admittance_controller">
    <param name="control_thread" value="$(arg control_thread)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
  </group>
  <include file="$(find fuzzy_walker)/launch/include/nodelet.launch">
    <arg name="name" value="admittance_controller"/>
    <arg name="type" value="fuzzy_walker/AdmittanceController"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
  </include>
</launch>

<launch>
  <!-- Loads fuzzy_walker/SafetySupervisor (cmd/vel in, cmd/safe out) into an existing nodelet manager. -->
  <arg name="manager" default="walker_manager" doc="name of the nodelet manager to load into"/>
  <arg name="standalone" default="false" doc="true: run in a process of its own (nodelet standalone) instead of in the manager"/>
  <arg name="require_base" default="true" doc="false only where no base publishes base/healthy (bench tests)"/>
  <arg name="ceiling" default="" doc="YAML of Safety.cfg keys: how far reconfigure may loosen each limit (empty: the launch values are the ceiling)"/>
  <arg name="base_link" default="" doc="the base link arming expects on base/interface (socketcan:can0, inproc:ranger, unix:ranger); empty: not checked"/>
  <arg name="control_thread" default="fw_control" doc="the thread its control callbacks run on (~control_thread): nodelets in one manager with the same name share it, so a command goes on without a thread wake-up; empty: a thread of its own"/>
  <group ns="safety_supervisor">
    <param name="control_thread" value="$(arg control_thread)"/>
    <param name="require_base" value="$(arg require_base)"/>
    <param name="base_link" value="$(arg base_link)"/>
    <rosparam if="$(eval ceiling != '')" command="load" file="$(arg ceiling)" ns="ceiling"/>
  </group>
  <include file="$(find fuzzy_walker)/launch/include/nodelet.launch">
    <arg name="name" value="safety_supervisor"/>
    <arg name="type" value="fuzzy_walker/SafetySupervisor"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
  </include>
</launch>

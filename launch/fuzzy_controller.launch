<launch>
  <!-- Loads fuzzy_walker/FuzzyController into an existing nodelet manager, with a user profile: its keys are the
       controller's dynamic_reconfigure parameters. The working side is read from profile/side (walker.launch
       loads the profile there), not from here. -->
  <arg name="manager" default="walker_manager" doc="name of the nodelet manager to load into"/>
  <arg name="standalone" default="false" doc="true: run in a process of its own (nodelet standalone) instead of in the manager"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="user" default="5" doc="paper user 1-5, loads config/users/userN.yaml"/>
  <arg name="profile" default="$(find fuzzy_walker)/config/users/user$(arg user).yaml" doc="or any profile YAML"/>
  <arg name="controller" default="fuzzy" doc="steering law at start: fuzzy or admittance (switchable live)"/>
  <arg name="control_thread" default="fw_control" doc="the thread its control callbacks run on (~control_thread): nodelets in one manager with the same name share it, so a command goes on without a thread wake-up; empty: a thread of its own"/>
  <group ns="fuzzy_controller">
    <param name="control_thread" value="$(arg control_thread)"/>
    <rosparam command="load" file="$(arg profile)"/>
    <param name="controller" value="$(arg controller)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
  </group>
  <include file="$(find fuzzy_walker)/launch/include/nodelet.launch">
    <arg name="name" value="fuzzy_controller"/>
    <arg name="type" value="fuzzy_walker/FuzzyController"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
  </include>
</launch>

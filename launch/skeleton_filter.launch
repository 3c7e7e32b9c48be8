<launch>
  <!-- Loads fuzzy_walker/SkeletonFilter into an existing nodelet manager. -->
  <arg name="manager" default="walker_manager" doc="name of the nodelet manager to load into"/>
  <arg name="standalone" default="false" doc="true: run in a process of its own (nodelet standalone) instead of in the manager"/>
  <arg name="base_frame" default="base_link"/>
  <group ns="skeleton_filter">
    <param name="base_frame" value="$(arg base_frame)"/>
  </group>
  <include file="$(find fuzzy_walker)/launch/include/nodelet.launch">
    <arg name="name" value="skeleton_filter"/>
    <arg name="type" value="fuzzy_walker/SkeletonFilter"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
  </include>
</launch>

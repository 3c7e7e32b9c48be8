<launch>
  <!-- Loads fuzzy_walker/SkeletonFilter into an existing nodelet manager. -->
  <arg name="manager" default="walker_manager" doc="name of the nodelet manager to load into"/>
  <arg name="standalone" default="false" doc="true: run in a process of its own (nodelet standalone) instead of in the manager"/>
  <arg name="base_frame" default="base_link"/>
  <node pkg="nodelet" type="nodelet" name="skeleton_filter" args="$(eval ('standalone ' if standalone else 'load ') + 'fuzzy_walker/SkeletonFilter' + ('' if standalone else ' ' + manager))" output="screen">
    <param name="base_frame" value="$(arg base_frame)"/>
  </node>
</launch>

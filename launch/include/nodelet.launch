<launch>
  <!-- One nodelet of the walker, loaded into the manager, or (standalone) in a process of its own: the one place
       the package makes that choice. The including file sets the nodelet's parameters in its namespace
       (<group ns="name">) and any remaps around the include. -->
  <arg name="name" doc="the node name"/>
  <arg name="type" doc="the nodelet type, e.g. fuzzy_walker/FtDriver"/>
  <arg name="manager" default="walker_manager" doc="the nodelet manager to load into"/>
  <arg name="standalone" default="false" doc="true: a process of its own (nodelet standalone) instead of the manager"/>
  <node pkg="nodelet" type="nodelet" name="$(arg name)" output="screen"
        args="$(eval ('standalone ' if standalone else 'load ') + type + ('' if standalone else ' ' + manager))"/>
</launch>

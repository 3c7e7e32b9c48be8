<launch>
  <!-- For test/python/test_dead_manager.py: walker.launch with synthetic inputs and ranger_base on the unix wire to
       a simulated base that the test runs in a process of its own, so that killing or freezing the manager
       leaves the base (and the master) running, as on a real walker. -->
  <arg name="wire"/>
  <arg name="ft_source" value="external"/>
  <arg name="camera" value="external"/>
  <arg name="base_interface" value="unix"/>
  <arg name="unix_wire" value="$(arg wire)"/>
  <include file="$(find fuzzy_walker)/launch/walker.launch" pass_all_args="true"/>
  <node pkg="fuzzy_walker" type="synthetic_inputs" name="synthetic_inputs">
    <param name="scenario" value="straight"/>
    <rosparam command="load" file="$(find fuzzy_walker)/config/users/user5.yaml"/>
  </node>
</launch>

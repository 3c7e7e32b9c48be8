<launch>
  <!-- Loads fuzzy_walker/FtDriver (ATI Axia80 / Net F/T over RDT) into an existing nodelet manager. -->
  <arg name="manager" default="walker_manager" doc="name of the nodelet manager to load into"/>
  <arg name="standalone" default="false" doc="true: run in a process of its own (nodelet standalone) instead of in the manager"/>
  <arg name="address" default="192.168.1.1" doc="sensor IP"/>
  <arg name="port" default="49152" doc="RDT UDP port of the sensor"/>
  <arg name="calibration_url" default="http://$(arg address)/netftcalapi.xml"/>
  <arg name="mode" default="realtime" doc="realtime (0x0002) or buffered (0x0003)"/>
  <arg name="tare_mode" default="software" doc="software (0x0042 to the sensor) or host"/>
  <arg name="frame_id" default="ft_sensor"/>
  <arg name="decimation" default="1"/>
  <arg name="realtime_priority" default="0" doc="SCHED_FIFO priority (1-99) of the receive thread; 0: normal scheduling"/>
  <arg name="handle_stage" default="false" doc="true: the handle quantities (ft/handle, parameters under handle_stage) in the receive thread, ft/raw only while subscribed"/>
  <arg name="coalesce" default="true" doc="with handle_stage: sleep between reads until just before the sample that closes the next ft/handle window (about four reads a window, not one per datagram)"/>
  <group ns="ft_driver">
    <param name="address" value="$(arg address)"/>
    <param name="port" value="$(arg port)"/>
    <param name="calibration_url" value="$(arg calibration_url)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="tare_mode" value="$(arg tare_mode)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="decimation" value="$(arg decimation)"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
    <param name="handle_stage" value="$(arg handle_stage)"/>
    <param name="coalesce" value="$(arg coalesce)"/>
  </group>
  <include file="$(find fuzzy_walker)/launch/include/nodelet.launch">
    <arg name="name" value="ft_driver"/>
    <arg name="type" value="fuzzy_walker/FtDriver"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone" value="$(arg standalone)"/>
  </include>
</launch>

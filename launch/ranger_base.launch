<launch>
  <!-- Loads fuzzy_walker/RangerBase (CAN base output) into an existing nodelet manager. -->
  <arg name="manager" default="walker_manager" doc="name of the nodelet manager to load into"/>
  <arg name="interface" default="socketcan" doc="socketcan (can0 on the walker), inproc (simulator in this manager) or unix (simulator in another process, on the wire unix_wire)"/>
  <arg name="unix_wire" default="ranger" doc="with interface:=unix: the wire's name, the same as the simulated base's"/>
  <arg name="can_device" default="can0"/>
  <arg name="cmd_topic" default="cmd/safe" doc="the command the base executes: the safety supervisor's output"/>
  <arg name="spot_turn" default="hold" doc="hold or spin: what omega with v = 0 does"/>
  <arg name="spin_bytes" default="angular" doc="angular (bytes 2-3) or lateral (bytes 4-5, wheel speed)"/>
  <arg name="publish_tf" default="false"/>
  <arg name="realtime_priority" default="0" doc="SCHED_FIFO priority (1-99) of the receive thread; 0: normal scheduling"/>
  <arg name="phase_lock" default="true" doc="true (default): the 50 Hz tick follows the commands' phase, each 0x111 a few ms after its command; false: a free-running tick (0-20 ms after it)"/>
  <arg name="send_delay" default="0.002" doc="[s] 0 to send_delay_max: how long after the latest recent command's arrival (relative to the commands' grid) a frame goes out"/>
  <arg name="send_delay_max" default="0.009" doc="[s] send_delay to half a period: the adaptive delay's ceiling after a command's expected arrival (lower it when raising the rate)"/>
  <arg name="commander" default="" doc="the node whose commands on cmd_topic it executes (the safety supervisor's: its manager's name, or /safety_supervisor standalone); empty: the manager it is loaded into. Any other publisher stops it (intruder)"/>
  <arg name="control_thread" default="fw_control" doc="the thread its commands come in on (~control_thread): nodelets in one manager with the same name share it, so a command goes on without a thread wake-up; empty: on its send thread"/>
  <node pkg="nodelet" type="nodelet" name="ranger_base" args="load fuzzy_walker/RangerBase $(arg manager)" output="screen">
    <param name="control_thread" value="$(arg control_thread)"/>
    <param name="commander" value="$(arg commander)"/>
    <remap from="base/cmd" to="$(arg cmd_topic)"/>
    <param name="interface" value="$(arg interface)"/>
    <param name="can_device" value="$(arg can_device)"/>
    <param name="unix_wire" value="$(arg unix_wire)"/>
    <param name="spot_turn" value="$(arg spot_turn)"/>
    <param name="spin_bytes" value="$(arg spin_bytes)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
    <param name="phase_lock" value="$(arg phase_lock)"/>
    <param name="send_delay" value="$(arg send_delay)"/>
    <param name="send_delay_max" value="$(arg send_delay_max)"/>
  </node>
</launch>

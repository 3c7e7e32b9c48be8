<launch>
  <!-- The walker graph for a simulated trial (scripts/trial starts this and owns /clock): walker.launch itself,
       with the hardware replaced at its real interfaces:
       - F/T: sim_ft_sensor is an Axia80 on loopback (RDT over UDP, calibration over HTTP), read by the real
         FtDriver nodelet;
       - base: SimRangerBase answers the real CAN frames of the RangerBase nodelet on the in-process wire;
       - camera: the trial runner publishes noisy, late, sometimes missing BODY_18 skeletons on
         body/skeleton_raw (camera:=external), like the ZED adapter does.
       Everything runs on the simulated clock (walker.launch sim_clock:=true, /use_sim_time), which the runner
       advances faster than real time. -->
  <arg name="rviz" default="false"/>
  <arg name="controller" default="admittance" doc="steering law at start; the runner switches it per experiment"/>
  <arg name="ft_rate" default="1000" doc="[Hz, wall clock] unused while the sensor samples the runner's wrenches (sampling wrench)"/>
  <arg name="rdt_port" default="49152"/>
  <arg name="http_port" default="18080"/>
  <arg name="speed" default="4" doc="simulated seconds per wall second (the runner's --speed)"/>
  <!-- Under a clock `speed` times faster than the wall, any hiccup of the loaded machine lasts that much
       longer in simulated time, so the freshness limits the supervisor and the controllers judge on that clock
       (F/T and base health, the F/T driver's silence) are scaled by `speed`, to keep their wall-clock meaning. Every other parameter
       keeps its default. -->
  <param name="safety_supervisor/ft_timeout" value="$(eval min(0.5, 0.1 * float(speed)))"/>
  <param name="safety_supervisor/base_timeout" value="$(eval min(1.0, 0.3 * float(speed)))"/>
  <param name="fuzzy_controller/handle_timeout" value="$(eval 0.1 * float(speed))"/>
  <param name="admittance_controller/handle_timeout" value="$(eval 0.1 * float(speed))"/>
  <!-- the supervisor's longest stall that is not a fault, 0.1 s of the wall clock; a longer one disarms -->
  <param name="safety_supervisor/max_stall" value="$(eval min(0.5, 0.1 * float(speed)))"/>
  <!-- the F/T driver's silence, judged on the simulated clock too, so a stall of the runner (the clock stands
       still with it) is no silence, and a late record of the loaded machine counts in wall-clock terms -->
  <param name="ft_driver/timeout" value="$(eval 0.1 * float(speed))"/>

  <node pkg="fuzzy_walker" type="sim_ft_sensor" name="sim_ft_sensor" output="screen" required="true">
    <param name="rate" value="$(arg ft_rate)"/>
    <param name="records_per_packet" value="1"/>
    <param name="sampling" value="wrench"/>  <!-- one record per wrench of the virtual user, on its simulated time -->
    <param name="port" value="$(arg rdt_port)"/>
    <param name="http_port" value="$(arg http_port)"/>
  </node>
  <arg name="camera" value="external"/>
  <arg name="ft_address" value="127.0.0.1"/>
  <arg name="ft_port" value="$(arg rdt_port)"/>
  <arg name="ft_calibration_url" value="http://127.0.0.1:$(arg http_port)/netftcalapi.xml"/>
  <arg name="base_interface" value="inproc"/>
  <arg name="sim_clock" value="true"/>
  <include file="$(find fuzzy_walker)/launch/walker.launch" pass_all_args="true"/>
  <!-- one true pose per clock step (10 ms): the runner waits for it before the user's next step -->
  <node pkg="nodelet" type="nodelet" name="sim_base" args="load fuzzy_walker/SimRangerBase walker_manager">
    <param name="pose_rate" value="100"/>
  </node>
</launch>

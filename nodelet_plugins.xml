<library path="lib/libfuzzy_walker_nodelets">
  <class name="fuzzy_walker/HandleStage" type="fuzzy_walker::HandleStageNodelet" base_class_type="nodelet::Nodelet">
    <description>Tares the handle wrench (ft/raw to ft/wrench) and derives push force and yaw torque (ft/handle).</description>
  </class>
  <class name="fuzzy_walker/SkeletonFilter" type="fuzzy_walker::SkeletonFilterNodelet" base_class_type="nodelet::Nodelet">
    <description>Brings 3D BODY_18 skeletons into the walker frame and flags unusable joints (body/skeleton).</description>
  </class>
  <class name="fuzzy_walker/AbductionEstimator" type="fuzzy_walker::AbductionEstimatorNodelet" base_class_type="nodelet::Nodelet">
    <description>Shoulder abduction of the working arm from each skeleton (intent/abduction).</description>
  </class>
  <class name="fuzzy_walker/AdmittanceController" type="fuzzy_walker::AdmittanceControllerNodelet" base_class_type="nodelet::Nodelet">
    <description>Conventional torque-only admittance controller, the paper's baseline (cmd/admittance).</description>
  </class>
  <class name="fuzzy_walker/FuzzyController" type="fuzzy_walker::FuzzyControllerNodelet" base_class_type="nodelet::Nodelet">
    <description>Admittance forward speed plus fuzzy(torque, abduction) steering, switchable live (cmd/vel).</description>
  </class>
  <class name="fuzzy_walker/WalkerViz" type="fuzzy_walker::WalkerVizNodelet" base_class_type="nodelet::Nodelet">
    <description>rviz markers for skeleton, abduction, wrench, command and controller state (viz/markers).</description>
  </class>
  <class name="fuzzy_walker/RangerBase" type="fuzzy_walker::RangerBaseNodelet" base_class_type="nodelet::Nodelet">
    <description>AgileX Ranger Mini V3 CAN output: 0x111 at 50 Hz with a command watchdog, CAN-mode re-enable, odometry, battery, diagnostics, base/healthy.</description>
  </class>
  <class name="fuzzy_walker/FtDriver" type="fuzzy_walker::FtDriverNodelet" base_class_type="nodelet::Nodelet">
    <description>ATI Axia80 / Net F/T over RDT (UDP): every record as ft/raw, tare, diagnostics, ft/healthy.</description>
  </class>
  <class name="fuzzy_walker/KeypointDepthInput" type="fuzzy_walker::KeypointDepthInputNodelet" base_class_type="nodelet::Nodelet">
    <description>Generic detector input: 2D BODY_18 keypoints + aligned depth + CameraInfo to a 3D skeleton (body/skeleton_raw).</description>
  </class>
  <class name="fuzzy_walker/SafetySupervisor" type="fuzzy_walker::SafetySupervisorNodelet" base_class_type="nodelet::Nodelet">
    <description>Owns the final command (cmd/vel to cmd/safe): fault rules, e-stop, degraded mode, limits.</description>
  </class>
  <!-- deprecated names, kept so that launch files written for them still load (CHANGELOG.rst, 0.3.0) -->
  <class name="fuzzy_walker/FtInput" type="fuzzy_walker::HandleStageNodelet" base_class_type="nodelet::Nodelet">
    <description>Deprecated: the old name of fuzzy_walker/HandleStage.</description>
  </class>
  <class name="fuzzy_walker/KeypointInput" type="fuzzy_walker::SkeletonFilterNodelet" base_class_type="nodelet::Nodelet">
    <description>Deprecated: the old name of fuzzy_walker/SkeletonFilter.</description>
  </class>
</library>

"""fuzzy_walker's Python side: the tools around the walker graph (scripts/ holds their entry points).

Programs: trial (the paper's experiments on the simulated walker), session (one participant on the real one),
calibrate, preflight, synthetic_inputs (demo.launch), pose_detector, and sim.participant (a virtual participant
for session). trial and session are thin programs on one toolkit, a job per module:
- graph: a graph of the tool's own (master, free ports, sim_trial.launch), waiting for a master, the signals
  that end a run; walker_client: what a tool sets on a running graph (reconfigure, services, preflight) and
  watches there; controllers: the controller configurations (CC, a profile, the fuzzy variants);
- recording: one rosbag recorder; runfolder: the run folders and atomic writes; topics: what is recorded and
  read back; manifest: a session's state; keys: the experimenter's keys;
- analysis: the Experiment-1 analysis; calibration: a profile's terms from it; metrics: per-trial measures;
  tables, figures and report: report.md, for trials and sessions alike;
- sim/: the virtual users, camera and skeletons, and the simulated clock and world.

The generated messages live beside this package as fuzzy_walker.msg (catkin joins the two)."""

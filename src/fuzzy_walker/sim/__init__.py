"""The simulated walker's people and sensors: ROS-free models of the virtual one-handed users and the courses
(model), the body-tracking camera (camera) and the BODY_18 skeleton geometry (skeleton), and their ROS side,
the simulated world a graph on sim_trial.launch runs in (clock, world) and the simulated participant of a session
(participant)."""

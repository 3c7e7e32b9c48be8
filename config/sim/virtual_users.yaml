# Virtual one-handed users for the simulated trials (scripts/trial). Everything here is an input to a
# simulation, not a measurement.
# - angle: the paper's Table I, shoulder abduction [deg] mean and sd while turning left (L), walking straight
#   (S) and turning right (R). The virtual user's angle follows its turning intent between these means, with
#   noise of these spreads.
# - push_force [N]: the steady forward push on the right handle. Chosen so that push_force x handle_offset
#   equals the user's |S-CC| wrist torque in Table III, i.e. the unintended torque the paper reports them
#   countering on a straight path.
# - anthropometrics [m]: plausible adult values (the paper gives none); they only shape the skeleton.
handle_offset: 0.30        # [m] lateral distance of the right handle from the F/T sensor's z axis
common:
  reaction_delay: 0.30     # [s] perception-to-action delay
  lookahead: 1.0           # [m] pure-pursuit look-ahead along the course
  heading_gain: 0.6        # [1/s] desired yaw rate per rad of heading error
  max_yaw_rate: 0.60       # [rad/s] the fastest turn the user asks for
  intent_yaw_rate: 0.15     # [rad/s] wanted yaw rate at which the user decides to turn (and 40 % of it to stop)
  intent_lag: 0.40         # [s] time constant of the shoulder following the intent
  angle_noise_time: 0.80   # [s] correlation time of the abduction noise (Table I spreads are stationary sds)
  torque_gain: 6.0         # [N m s/rad] the user's learnt wrist torque per rad/s of desired yaw rate (CC)
  correction_proportional: 2.0  # [N m per rad/s] the wrist reacts at once to a yaw-rate error
  correction_gain: 3.0     # [N m per rad/s, per second] and keeps twisting while the error lasts
  correction_leak: 6.0     # [s] the wrist relaxes an unneeded correction with this time constant
  pc_wrist_error: 0.10     # [rad/s] under PC, a yaw-rate error this large ...
  pc_wrist_patience: 1.0   # [s] ... lasting this long makes the wrist join in
  pc_wrist_relax: 1.0      # [s] time constant of letting go of a correction that is no longer needed (PC)
  wrist_noise: 0.15        # [N m] sd of wrist torque tremor
  max_wrist: 10.0          # [N m] wrist strength
  gait_frequency: 0.9      # [Hz] step frequency: the cyclic push that the window-60 moving average removes
  gait_amplitude: 0.15     # fraction of the push force
  ramp_time: 1.5           # [s] push build-up at the start and release at the end
  # The hand also leans on the handle (the paper reports no vertical load; plausible values, not measured): a
  # mean downward force with a gait oscillation in phase with the push's, so both dip together, the hardest
  # case for the contact test (core/contact.h), which must not call a gait's dip a release.
  lean_force: 20.0         # [N] mean downward force on the handle while walking
  lean_gait_amplitude: 0.30  # fraction of the lean force, at gait_frequency
users:
  1: {angle: {L: [25.97, 5.13], S: [19.64, 1.89], R: [15.04, 2.78]}, push_force: 13.4,
      anthropometrics: {shoulder_height: 1.42, upper_arm: 0.30, forearm: 0.27, shoulder_half_width: 0.18, hip_height: 0.95}}
  2: {angle: {L: [25.59, 8.49], S: [20.48, 1.19], R: [17.81, 2.23]}, push_force: 15.9,
      anthropometrics: {shoulder_height: 1.47, upper_arm: 0.32, forearm: 0.28, shoulder_half_width: 0.19, hip_height: 0.98}}
  3: {angle: {L: [27.97, 8.42], S: [18.69, 1.80], R: [16.01, 4.26]}, push_force: 12.8,
      anthropometrics: {shoulder_height: 1.36, upper_arm: 0.29, forearm: 0.26, shoulder_half_width: 0.17, hip_height: 0.91}}
  4: {angle: {L: [32.27, 7.56], S: [24.02, 4.67], R: [22.92, 3.51]}, push_force: 18.0,
      anthropometrics: {shoulder_height: 1.50, upper_arm: 0.33, forearm: 0.29, shoulder_half_width: 0.20, hip_height: 1.00}}
  5: {angle: {L: [39.06, 1.57], S: [27.17, 0.66], R: [20.34, 2.88]}, push_force: 7.1,
      anthropometrics: {shoulder_height: 1.40, upper_arm: 0.30, forearm: 0.27, shoulder_half_width: 0.18, hip_height: 0.94}}

# fuzzy_walker user profile written by `calibrate` from session P07, Experiment 1 (3 trials).
# Centres are the Experiment-1 means per direction of movement (an outer one moved out where it lies
# too near straight walking); neighbouring terms cross where the two directions' Experiment-1
# distributions are equally likely, at least 1.64 sd of the middle one from its centre (the spread rule).
# Torque terms on the working hand's grip torque: Neutral is the relaxed hand (0), Negative and
# Positive the deliberate twist (turning minus straight walking in Experiment 1).
# Angles in deg, torques in N m. Load with walker.launch profile:=THIS.
side: right
torque_source: grip
angle_low_center: 19.9797
angle_low_width: 2.9933
angle_middle_center: 27.0284
angle_middle_width: 2.9933
angle_high_center: 37.7139
angle_high_width: 3.2651
torque_negative_center: -2.3700
torque_negative_width: 0.9070
torque_neutral_center: 0.0000
torque_neutral_width: 0.5975
torque_positive_center: 1.8609
torque_positive_width: 0.9830
rule_middle_positive: 3  # differs from the paper's table (see calibration.GRIP_RULES)

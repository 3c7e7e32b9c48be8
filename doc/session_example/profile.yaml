# fuzzy_walker user profile written by `calibrate` from session P07, Experiment 1 (3 trials).
# Centres are the Experiment-1 means per direction of movement (an outer one moved out where it lies
# too near straight walking); neighbouring terms cross where the two directions' Experiment-1
# distributions are equally likely, at least 1.64 sd of the middle one from its centre (the spread rule).
# Torque terms on the working hand's grip torque: Neutral is the relaxed hand (0), Negative and
# Positive the deliberate twist (turning minus straight walking in Experiment 1).
# Angles in deg, torques in N m. Load with walker.launch profile:=THIS.
side: right
torque_source: grip
angle_low_center: 19.8743
angle_low_width: 3.0362
angle_middle_center: 27.0241
angle_middle_width: 3.0362
angle_high_center: 37.6783
angle_high_width: 3.2226
torque_negative_center: -2.3494
torque_negative_width: 0.8955
torque_neutral_center: 0.0000
torque_neutral_width: 0.5867
torque_positive_center: 1.8612
torque_positive_width: 0.9941
rule_middle_positive: 3  # differs from the paper's table (see calibration.GRIP_RULES)

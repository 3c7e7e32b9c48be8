# fuzzy_walker user profile template for a new participant.
# Fill the centres from an Experiment-1 recording (rosrun fuzzy_walker calibrate ... writes this file), or by hand.
# side: the working arm. For a left arm, Low is the LEFT-turn angle and High the RIGHT-turn angle (abduction
# rises when turning towards the impaired side), and the rule table is mirrored automatically.
# Widths: Gaussian standard deviations; a third of the gap to the nearest neighbouring centre is a good start.
# torque_source: which handle torque the torque terms are on. sensor (the paper's): the sensor's yaw torque, which
# with one hand includes the push's lever arm, so Neutral sits at the walking push's torque. grip: the hand's own
# torque about its grip (the lever arm taken out), so Neutral is a relaxed hand at 0 and Negative / Positive the
# deliberate twist (calibrate --torque-source grip).
side: right
torque_source: sensor
angle_low_center: 20.0       # [deg] right turn (right arm)
angle_low_width: 2.0
angle_middle_center: 27.0    # [deg] straight
angle_middle_width: 2.0
angle_high_center: 39.0      # [deg] left turn (right arm)
angle_high_width: 4.0
torque_negative_center: -4.0 # [N m] right turn
torque_negative_width: 1.6667
torque_neutral_center: 1.0   # [N m] straight
torque_neutral_width: 1.6667
torque_positive_center: 6.0  # [N m] left turn
torque_positive_width: 1.6667

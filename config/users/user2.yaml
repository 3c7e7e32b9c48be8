# fuzzy_walker user profile: paper user 2 (Table I), right working arm.
# Loaded into the fuzzy_controller's private namespace; every key is a dynamic_reconfigure parameter, so a
# lab can tune it live and write the result back here. Angles in deg, torques in N m, widths are Gaussian
# standard deviations. Table I: L 25.59 +- 8.49, S 20.48 +- 1.19, R 17.81 +- 2.23 deg.
# Widths: a third of the gap to the nearest neighbouring centre (see README, "The fuzzy system").
side: right
angle_low_center: 17.81      # right turn
angle_low_width: 0.8900
angle_middle_center: 20.48   # straight
angle_middle_width: 0.8900
angle_high_center: 25.59     # left turn
angle_high_width: 1.7033
torque_negative_center: -4.0   # right turn (the paper's values for user 5)
torque_negative_width: 1.6667
torque_neutral_center: 1.0     # straight
torque_neutral_width: 1.6667
torque_positive_center: 6.0    # left turn
torque_positive_width: 1.6667

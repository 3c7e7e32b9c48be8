# fuzzy_walker user profile: paper user 3 (Table I), right working arm.
# Loaded into the fuzzy_controller's private namespace; every key is a dynamic_reconfigure parameter, so a
# lab can tune it live and write the result back here. Angles in deg, torques in N m, widths are Gaussian
# standard deviations. Table I: L 27.97 +- 8.42, S 18.69 +- 1.80, R 16.01 +- 4.26 deg.
# Widths: a third of the gap to the nearest neighbouring centre (see README, "The fuzzy system").
side: right
angle_low_center: 16.01      # right turn
angle_low_width: 0.8933
angle_middle_center: 18.69   # straight
angle_middle_width: 0.8933
angle_high_center: 27.97     # left turn
angle_high_width: 3.0933
torque_negative_center: -4.0   # right turn (the paper's values for user 5)
torque_negative_width: 1.6667
torque_neutral_center: 1.0     # straight
torque_neutral_width: 1.6667
torque_positive_center: 6.0    # left turn
torque_positive_width: 1.6667

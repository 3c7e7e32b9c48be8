# The two handle quantities the controllers use, taken from the tared wrench in the walker frame.
std_msgs/Header header         # stamp of the wrench sample
float64 push_force             # [N] along the walker's forward axis, positive = pushing forward
float64 yaw_torque             # [N m] about the vertical axis, positive = counter-clockwise (left turn)

# Which safety rule is in force and why, with the command that went to the base.
std_msgs/Header header
string rule        # ok, estop, base_fault, ft_stale, ft_unhealthy, no_hand, contact_doubtful, bad_command,
                   # vision_degraded (the first that applies, in this order)
string reason      # human-readable
bool estop         # the latched e-stop is engaged
bool degraded      # vision lost: straight ahead at reduced speed
float64 linear_x   # [m/s] sent to the base
float64 angular_z_dps  # [deg/s] sent to the base

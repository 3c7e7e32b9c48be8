# Which safety rule is in force and why, with the command that went to the base.
std_msgs/Header header
string rule        # unconfigured, estop, base_fault, ft_stale, ft_unhealthy, overload, bad_command, disarmed,
                   # no_hand, contact_doubtful, vision_degraded (the first that applies, in this order), or ok
string reason      # human-readable
bool armed         # a person armed the walker (safety/arm) and no latching fault has disarmed it since
string latched     # while disarmed by a latching fault: which, and why (empty otherwise)
bool estop         # the latched e-stop is engaged
bool degraded      # vision lost: straight ahead at reduced speed
float64 linear_x   # [m/s] sent to the base
float64 angular_z_dps  # [deg/s] sent to the base

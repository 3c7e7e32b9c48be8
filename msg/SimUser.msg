# Ground truth of the virtual one-handed user in a simulated trial (scripts/trial); never from hardware.
std_msgs/Header header
uint8 user                     # paper user 1-5
string task                    # S, SL or SR
uint8 repetition               # 1-based
string controller              # CC (conventional admittance) or PC (proposed fuzzy)
string phase                   # direction of movement now: L, S or R (turn zone of the course, or straight)
float64 push_force             # [N] forward push on the right handle
float64 vertical_load          # [N] downward lean on it (config/sim/virtual_users.yaml lean_force)
float64 wrist_torque           # [N m] yaw torque the wrist adds, positive = counter-clockwise
float64 unintended_torque      # [N m] yaw torque of the one-handed push itself
float64 handle_torque          # [N m] sum of the two, what the F/T sensor is given
float64 abduction_deg          # [deg] true shoulder abduction
float64 desired_yaw_rate       # [rad/s] what the user wants
float64 progress               # [m] along the course
float64 path_error             # [m] lateral distance from the course, left positive
float64 x                      # [m] walker pose in the course frame
float64 y                      # [m]
float64 yaw                    # [rad]
bool released                  # the user has let go at the end of the course

# What a controller did in one control period.
std_msgs/Header header
string controller              # "fuzzy" or "admittance": the steering law in force
bool handle_valid              # F/T input fresh
bool angle_valid               # abduction fresh and valid (fuzzy law only)
float64 push_force             # [N]
float64 yaw_torque             # [N m] filtered torque given to the steering law (the torque_source's)
string torque_source           # "sensor" or "grip": which HandleInput torque the steering law reads
float64 angle_deg              # [deg] abduction given to the fuzzy law
float64[9] rule_activation     # fuzzy rule strengths, [angle Low, Middle, High] x [torque Negative, Neutral, Positive]
float64[5] steer_strength      # aggregated strength of Sharp Right, Gentle Right, Straight, Gentle Left, Sharp Left
float64 linear_x               # [m/s] commanded
float64 angular_z_dps          # [deg/s] commanded
string note                    # why the command is limited or zero, empty when not
uint8 contact                  # HandleInput CONTACT_* of the sample behind the command (RELEASED when stale)
uint32 resets                  # how often the laws were reset (stale input or contact lost while running) since start
bool adaptation                # the online adaptation of the abduction terms is on (fuzzy law; adapt_middle)
float64 middle_centre_deg      # [deg] Middle abduction centre in force: the calibrated one + middle_offset_deg
float64 middle_offset_deg      # [deg] how far the adaptation moved the abduction terms (0 while it is off)
bool adapting                  # the adaptation learnt in this period (confident straight walking)

# Shoulder abduction of the working arm: angle between shoulder->elbow and shoulder->hip.
std_msgs/Header header         # stamp of the skeleton it came from
string side                    # "right" or "left"
bool valid                     # false when shoulder, elbow or hip is invalid, or a segment is degenerate
float64 angle_raw_deg          # [deg] this skeleton's angle (0 when not valid)
float64 angle_deg              # [deg] moving average of the valid raw angles (the controller's input)

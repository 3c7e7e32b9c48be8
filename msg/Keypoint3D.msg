# One BODY_18 joint in 3D.
geometry_msgs/Point position   # [m] in header.frame_id of the enclosing Skeleton
float32 confidence             # [0, 1]
bool valid                     # false: hidden (ZED sends NaN), low confidence, or implausible jump

# One person's BODY_18 skeleton (COCO-18 order: 0 nose, 1 neck, 2/3/4 right shoulder/elbow/wrist,
# 5/6/7 left shoulder/elbow/wrist, 8/9/10 right hip/knee/ankle, 11/12/13 left hip/knee/ankle,
# 14/15 right/left eye, 16/17 right/left ear).
std_msgs/Header header
int32 track_id                 # stable id of the tracked person, -1 if unknown
fuzzy_walker/Keypoint3D[18] keypoints

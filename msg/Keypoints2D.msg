# A detector's BODY_18 keypoints for one person (OpenPose COCO-18, a MediaPipe mapping, ...), in the image
# that the aligned depth image and CameraInfo describe.
std_msgs/Header header   # stamp of the image; frame_id = the camera's optical frame
int32 track_id           # the detector's id for this person, -1 if none
fuzzy_walker/Keypoint2D[18] keypoints

"""pose_detector: MediaPipe Pose on camera/image, as the body keypoint source for cameras without body tracking.

  mode keypoints (walker.launch camera:=rgbd): body/keypoints_2d (fuzzy_walker/Keypoints2D, BODY_18, in the
      image), for KeypointDepthInput to deproject with the aligned depth image.
  mode world (camera:=webcam): body/skeleton_raw (fuzzy_walker/Skeleton) straight from MediaPipe's metric world
      landmarks, in ~frame_id (an optical frame), the hips' midpoint ~world_distance ahead of the camera.

Every output keeps the image's header (the capture stamp). Frames that arrive while one is being processed
replace each other in a one-frame slot (the newest wins), so the detector never queues. A frame without a person
gives an all-undetected message, so that the graph downstream reports "invalid" at the image rate rather than
going silent. Diagnostics on /diagnostics as "pose_detector: pose"."""
import os
import sys
import threading
import time

import numpy as np
import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import Image

from fuzzy_walker.msg import Keypoint2D, Keypoint3D, Keypoints2D, Skeleton
from fuzzy_walker.pose import (BODY18_COUNT, LatestFrame, ModelUnavailable, body18_keypoints, body18_world,
                               check_model_complexity)

MODES = ("keypoints", "world")


def landmark_array(landmark_list):
    """A MediaPipe landmark list -> (33, 4) x, y, z, visibility."""
    return np.array([(m.x, m.y, m.z, m.visibility) for m in landmark_list.landmark], dtype=np.float64)


class ImageRejected(ValueError):
    pass


def rgb_from_image(msg, bridge):
    """sensor_msgs/Image -> contiguous HxWx3 uint8 RGB, or ImageRejected with the reason."""
    from cv_bridge import CvBridgeError
    if msg.width == 0 or msg.height == 0 or len(msg.data) == 0:
        raise ImageRejected("empty image (%d x %d, %d bytes)" % (msg.width, msg.height, len(msg.data)))
    if len(msg.data) < msg.step * msg.height or msg.step == 0:
        raise ImageRejected("image data of %d bytes is shorter than step %d x height %d"
                            % (len(msg.data), msg.step, msg.height))
    try:
        rgb = bridge.imgmsg_to_cv2(msg, "rgb8")
    except (CvBridgeError, TypeError, ValueError) as e:
        raise ImageRejected("encoding %r cannot be read as a colour image: %s" % (msg.encoding, e))
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ImageRejected("encoding %r gave an array of shape %s" % (msg.encoding, rgb.shape))
    return np.ascontiguousarray(rgb)


def read_params(get):
    """The node's parameters through get(name, default) (rospy.get_param): (values, problems). A value of the
    wrong type, NaN or out of range is a problem naming the parameter, never an exception."""
    v, problems = {}, []

    def number(name, default, lo, hi, unit=""):
        raw = get("~" + name, default)
        try:
            x = float(raw)
        except (TypeError, ValueError):
            x = float("nan")
        if isinstance(raw, bool) or not lo <= x <= hi:  # NaN fails the comparison too
            problems.append("~%s must be a number in [%g, %g]%s, not %r" % (name, lo, hi, unit, raw))
        v[name] = x

    v["mode"] = get("~mode", "keypoints")
    if v["mode"] not in MODES:
        problems.append("~mode must be one of %s, not %r" % (", ".join(MODES), v["mode"]))
    c = get("~model_complexity", 1)
    if isinstance(c, bool) or not isinstance(c, int):
        problems.append("~model_complexity must be an integer, not %r" % (c,))
    v["model_complexity"] = c
    number("min_visibility", 0.5, 0.0, 1.0)
    number("min_detection_confidence", 0.5, 0.0, 1.0)
    number("min_tracking_confidence", 0.5, 0.0, 1.0)
    number("world_distance", 1.5, 0.3, 5.0, " m")
    v["frame_id"] = get("~frame_id", "")
    if not isinstance(v["frame_id"], str):
        problems.append("~frame_id must be a string, not %r" % (v["frame_id"],))
    return v, problems


class PoseDetector:
    def __init__(self):
        p, problems = read_params(rospy.get_param)
        self.mode, self.complexity, self.frame_id = p["mode"], p["model_complexity"], p["frame_id"]
        self.min_visibility, self.world_distance = p["min_visibility"], p["world_distance"]
        min_detection, min_tracking = p["min_detection_confidence"], p["min_tracking_confidence"]
        try:
            import mediapipe
        except ImportError as e:
            problems.append("mediapipe is not importable by %s (%s): scripts/setup.sh installs it into the project's "
                            "venv; start this node with that venv's python (pose_detector.launch arg python)"
                            % (sys.executable, e))
        else:
            try:
                if not any(why.startswith("~model_complexity") for why in problems):  # not already refused
                    check_model_complexity(os.path.dirname(mediapipe.__file__), self.complexity)
            except ModelUnavailable as e:
                problems.append("~" + str(e))
        if problems:
            for why in problems:
                rospy.logfatal("pose_detector: %s", why)
            raise SystemExit(2)

        from cv_bridge import CvBridge
        self.bridge = CvBridge()
        # the legacy solution API (every MediaPipe wheel from 0.10.11 on has it), in video mode: the detector
        # runs only when tracking is lost, so a steady stream costs one landmark pass per frame
        self.pose = mediapipe.solutions.pose.Pose(static_image_mode=False, model_complexity=self.complexity,
                                                  smooth_landmarks=True, enable_segmentation=False,
                                                  min_detection_confidence=min_detection,
                                                  min_tracking_confidence=min_tracking)
        self.slot = LatestFrame()
        self.processed = 0
        self.with_person = 0
        self.rejected = 0
        self.last_problem = ""
        self.busy_s = 0.0
        self.last_image = None
        self.lock = threading.Lock()
        if self.mode == "keypoints":
            self.pub = rospy.Publisher("body/keypoints_2d", Keypoints2D, queue_size=2)
        else:
            self.pub = rospy.Publisher("body/skeleton_raw", Skeleton, queue_size=2)
        self.diag_pub = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=2)
        self.worker = threading.Thread(target=self.run, name="pose_detector", daemon=True)
        self.worker.start()
        # queue_size 1 and a buffer for a whole 1080p RGB frame: rospy never holds a backlog either
        self.sub = rospy.Subscriber("camera/image", Image, self.image_cb, queue_size=1, buff_size=1 << 24)
        self.diag_timer = rospy.Timer(rospy.Duration(1.0), self.publish_diagnostics)
        rospy.on_shutdown(self.slot.close)
        rospy.loginfo("pose_detector: mode %s, model_complexity %d, min_visibility %.2f -> %s", self.mode,
                      self.complexity, self.min_visibility, self.pub.resolved_name)

    def image_cb(self, msg):
        with self.lock:
            self.last_image = time.monotonic()
        self.slot.put(msg)

    def run(self):
        while not rospy.is_shutdown():
            msg = self.slot.take(0.5)
            if msg is None:
                continue
            try:
                rgb = rgb_from_image(msg, self.bridge)
            except ImageRejected as e:
                with self.lock:
                    self.rejected += 1
                    self.last_problem = str(e)
                rospy.logwarn_throttle_identical(2.0, "pose_detector: frame dropped: %s" % e)
                continue
            t0 = time.monotonic()
            try:
                result = self.pose.process(rgb)
            except Exception as e:  # MediaPipe's own errors: report, skip the frame, keep running
                with self.lock:
                    self.rejected += 1
                    self.last_problem = "MediaPipe failed on a frame: %s" % e
                rospy.logwarn_throttle(2.0, "pose_detector: MediaPipe failed on a %dx%d frame: %s"
                                       % (msg.width, msg.height, e))
                continue
            with self.lock:
                self.busy_s += time.monotonic() - t0
                self.processed += 1
                self.with_person += result.pose_landmarks is not None
            if self.mode == "keypoints":
                self.pub.publish(self.keypoints_msg(msg, result, rgb.shape[1], rgb.shape[0]))
            else:
                self.pub.publish(self.skeleton_msg(msg, result))

    def keypoints_msg(self, image, result, width, height):
        out = Keypoints2D(header=image.header, track_id=-1)
        out.keypoints = [Keypoint2D(u=-1.0, v=-1.0, confidence=0.0) for _ in range(BODY18_COUNT)]
        if result.pose_landmarks is not None:
            out.track_id = 0  # one person: MediaPipe's legacy Pose tracks a single body
            kp = body18_keypoints(landmark_array(result.pose_landmarks), width, height, self.min_visibility)
            for j in range(BODY18_COUNT):
                out.keypoints[j] = Keypoint2D(u=kp[j, 0], v=kp[j, 1], confidence=kp[j, 2])
        return out

    def skeleton_msg(self, image, result):
        out = Skeleton(header=image.header, track_id=-1)
        if self.frame_id:
            out.header.frame_id = self.frame_id
        out.keypoints = [Keypoint3D(confidence=0.0, valid=False) for _ in range(BODY18_COUNT)]
        if result.pose_world_landmarks is not None:
            out.track_id = 0
            pos, conf, valid = body18_world(landmark_array(result.pose_world_landmarks), self.world_distance,
                                            self.min_visibility)
            for j in range(BODY18_COUNT):
                k = out.keypoints[j]
                k.position.x, k.position.y, k.position.z = pos[j]
                k.confidence, k.valid = conf[j], bool(valid[j])
        return out

    def publish_diagnostics(self, _event):
        with self.lock:
            processed, person, rejected = self.processed, self.with_person, self.rejected
            busy, last, problem = self.busy_s, self.last_image, self.last_problem
        st = DiagnosticStatus(name="pose_detector: pose", hardware_id="mediapipe")
        silent = last is None or time.monotonic() - last > 2.0
        if silent:
            st.level, st.message = DiagnosticStatus.WARN, "no image on %s" % self.sub.resolved_name
        elif processed == 0:
            st.level, st.message = DiagnosticStatus.WARN, "no readable frame: %s" % problem
        elif person == 0:
            st.level, st.message = DiagnosticStatus.WARN, "no person found"
        else:
            st.level, st.message = DiagnosticStatus.OK, "tracking"
        st.values = [KeyValue("mode", self.mode), KeyValue("model_complexity", str(self.complexity)),
                     KeyValue("frames received", str(self.slot.received)),
                     KeyValue("frames processed", str(processed)),
                     KeyValue("frames dropped (detector busy)", str(self.slot.dropped)),
                     KeyValue("frames rejected", str(rejected)),
                     KeyValue("frames with a person", str(person)),
                     KeyValue("mean processing [ms]", "%.1f" % (1000.0 * busy / processed if processed else 0.0)),
                     KeyValue("last problem", problem)]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = rospy.Time.now()
        self.diag_pub.publish(arr)


def main(argv=None):
    rospy.init_node("pose_detector")
    try:
        PoseDetector()
    except SystemExit as e:
        return e.code
    rospy.spin()
    return 0

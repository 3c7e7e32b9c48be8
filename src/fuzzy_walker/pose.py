"""MediaPipe Pose to BODY_18, with neither ROS nor MediaPipe imported: the mapping of the 33 landmarks onto the
COCO-18 order that the skeleton path uses, visibility as confidence, the metric "world" landmarks as a skeleton
in a camera optical frame, which pose models a MediaPipe install ships, and the one-frame slot that makes the
detector drop frames instead of queueing them.

Landmarks come in as arrays of shape (33, 4): x, y, z, visibility. Image landmarks have x, y normalised to the
image's width and height; world landmarks are in metres, origin at the midpoint of the hips, axes parallel to the
camera's (x right, y down in the image; z grows away from the camera)."""
import math
import os
import threading

import numpy as np

BODY18_COUNT = 18
NECK = 1
# BODY_18 joint -> MediaPipe landmark (None: the neck, which MediaPipe lacks; it is the shoulders' midpoint).
# Left and right are the person's own in both, so no swap: MediaPipe 11/12 are the left/right shoulder.
BODY18_FROM_MEDIAPIPE = (
    0,     # 0 nose
    None,  # 1 neck = midpoint of the shoulders (MediaPipe 11, 12)
    12,    # 2 right shoulder
    14,    # 3 right elbow
    16,    # 4 right wrist
    11,    # 5 left shoulder
    13,    # 6 left elbow
    15,    # 7 left wrist
    24,    # 8 right hip
    26,    # 9 right knee
    28,    # 10 right ankle
    23,    # 11 left hip
    25,    # 12 left knee
    27,    # 13 left ankle
    5,     # 14 right eye
    2,     # 15 left eye
    8,     # 16 right ear
    7,     # 17 left ear
)
MEDIAPIPE_SHOULDERS = (11, 12)
MEDIAPIPE_LANDMARKS = 33

# model_complexity -> the landmark model MediaPipe loads from <mediapipe>/modules/pose_landmark/
POSE_LANDMARK_MODELS = {0: "pose_landmark_lite.tflite", 1: "pose_landmark_full.tflite", 2: "pose_landmark_heavy.tflite"}
POSE_DETECTION_MODEL = "pose_detection.tflite"  # <mediapipe>/modules/pose_detection/, every complexity


class ModelUnavailable(ValueError):
    """A model option whose files the installed MediaPipe does not ship (MediaPipe would download them)."""


def shipped_complexities(mediapipe_dir):
    """The model complexities whose model files are inside the MediaPipe package at mediapipe_dir."""
    if not os.path.isfile(os.path.join(mediapipe_dir, "modules", "pose_detection", POSE_DETECTION_MODEL)):
        return []
    return sorted(c for c, name in POSE_LANDMARK_MODELS.items()
                  if os.path.isfile(os.path.join(mediapipe_dir, "modules", "pose_landmark", name)))


def check_model_complexity(mediapipe_dir, complexity):
    """Raises ModelUnavailable unless the package ships every file that model_complexity needs: MediaPipe
    fetches a missing model from the internet at start-up, which a walker must not depend on."""
    if complexity not in POSE_LANDMARK_MODELS:
        raise ModelUnavailable("model_complexity must be one of %s, not %r" % (sorted(POSE_LANDMARK_MODELS), complexity))
    shipped = shipped_complexities(mediapipe_dir)
    if complexity not in shipped:
        raise ModelUnavailable(
            "model_complexity %d needs modules/pose_landmark/%s, which the MediaPipe package in %s does not ship; "
            "MediaPipe would download it at run time, and fuzzy_walker refuses to. Shipped: %s"
            % (complexity, POSE_LANDMARK_MODELS[complexity], mediapipe_dir,
               ", ".join("model_complexity %d" % c for c in shipped) or "none"))


def _check_landmarks(landmarks):
    a = np.asarray(landmarks, dtype=np.float64)
    if a.shape != (MEDIAPIPE_LANDMARKS, 4):
        raise ValueError("expected (33, 4) landmarks (x, y, z, visibility), got shape %s" % (a.shape,))
    return a


def _confidence(visibility):
    """MediaPipe's visibility as a confidence in [0, 1]; non-finite -> 0."""
    return float(min(1.0, max(0.0, visibility))) if math.isfinite(visibility) else 0.0


def body18_keypoints(landmarks, width, height, min_visibility):
    """Image landmarks (33, 4) -> BODY_18 keypoints (18, 3): u, v [px] and confidence [0, 1].

    A joint below min_visibility, outside the image or non-finite is not detected: u = v = -1 (the Keypoint2D
    convention), its confidence the visibility. No NaN comes out. The neck is the shoulders' midpoint, found only
    when both are, with the lower of their confidences."""
    a = _check_landmarks(landmarks)
    out = np.empty((BODY18_COUNT, 3))
    found = np.zeros(BODY18_COUNT, dtype=bool)
    for j, m in enumerate(BODY18_FROM_MEDIAPIPE):
        if m is None:
            continue
        x, y, _, vis = a[m]
        conf = _confidence(vis)
        u, v = x * width, y * height
        ok = math.isfinite(u) and math.isfinite(v) and 0.0 <= u < width and 0.0 <= v < height and conf >= min_visibility
        out[j] = (u, v, conf) if ok else (-1.0, -1.0, conf)
        found[j] = ok
    r, l = BODY18_FROM_MEDIAPIPE.index(MEDIAPIPE_SHOULDERS[1]), BODY18_FROM_MEDIAPIPE.index(MEDIAPIPE_SHOULDERS[0])
    conf = min(out[r, 2], out[l, 2])
    if found[r] and found[l]:
        out[NECK] = ((out[r, 0] + out[l, 0]) / 2.0, (out[r, 1] + out[l, 1]) / 2.0, conf)
    else:
        out[NECK] = (-1.0, -1.0, conf)
    return out


def body18_world(world_landmarks, distance, min_visibility):
    """World landmarks (33, 4) -> a BODY_18 skeleton in the camera's optical frame (x right, y down, z forward):
    positions (18, 3) [m], confidence (18,) and valid (18,).

    MediaPipe's world landmarks are metric but centred on the hips, so the skeleton is placed with that midpoint
    `distance` metres along the optical axis: angles between body segments (the abduction) are as MediaPipe
    estimated them, the absolute position is an assumption. Invalid joints sit at (0, 0, 0), never NaN."""
    if not (math.isfinite(distance) and distance > 0.0):
        raise ValueError("distance must be > 0 m, not %r" % (distance,))
    a = _check_landmarks(world_landmarks)
    pos = np.zeros((BODY18_COUNT, 3))
    conf = np.zeros(BODY18_COUNT)
    valid = np.zeros(BODY18_COUNT, dtype=bool)
    for j, m in enumerate(BODY18_FROM_MEDIAPIPE):
        if m is None:
            continue
        conf[j] = _confidence(a[m, 3])
        p = a[m, :3] + (0.0, 0.0, distance)
        if np.all(np.isfinite(p)) and conf[j] >= min_visibility:
            pos[j], valid[j] = p, True
    r, l = BODY18_FROM_MEDIAPIPE.index(MEDIAPIPE_SHOULDERS[1]), BODY18_FROM_MEDIAPIPE.index(MEDIAPIPE_SHOULDERS[0])
    conf[NECK] = min(conf[r], conf[l])
    if valid[r] and valid[l]:
        pos[NECK], valid[NECK] = (pos[r] + pos[l]) / 2.0, True
    return pos, conf, valid


def segment_angle_deg(vertex, a, b):
    """Angle [deg] at `vertex` between vertex->a and vertex->b (the abduction with shoulder, elbow, hip); NaN if a
    segment is degenerate. Used by the benchmark to compare the two modes' geometry on the same images; the
    walker's abduction is AbductionEstimator's."""
    u, w = np.asarray(a, float) - vertex, np.asarray(b, float) - vertex
    nu, nw = np.linalg.norm(u), np.linalg.norm(w)
    if not (nu > 1e-6 and nw > 1e-6):
        return float("nan")
    return math.degrees(math.acos(max(-1.0, min(1.0, float(u.dot(w) / (nu * nw))))))


class LatestFrame:
    """A one-frame slot between the camera callback and the detector thread: put() replaces a frame the detector
    has not started on (and counts it as dropped), take() waits for the newest. So the detector runs at the
    camera's rate or below it, and never works through a backlog of old frames."""

    def __init__(self):
        self._cv = threading.Condition()
        self._frame = None
        self._closed = False
        self.received = 0
        self.dropped = 0

    def put(self, frame):
        with self._cv:
            self.received += 1
            if self._frame is not None:
                self.dropped += 1
            self._frame = frame
            self._cv.notify()

    def take(self, timeout):
        """The newest frame, or None after timeout [s] or once closed."""
        with self._cv:
            if self._frame is None and not self._closed:
                self._cv.wait(timeout)
            frame, self._frame = self._frame, None
            return frame

    def close(self):
        with self._cv:
            self._closed = True
            self._cv.notify_all()

"""BODY_18 joint positions of a user standing behind the walker, and the Skeleton message they make.

Walker frame (base_link): x forward, y left, z up, metres. The user stands `behind` metres behind base_link; the
working arm's shoulder abduction (the angle between shoulder->elbow and shoulder->hip, as the estimator computes
it) is set exactly, its forearm reaches forward to the handle, and the other (impaired) arm hangs by the side.
The geometry is ROS-free; skeleton_message() is the one place a synthetic skeleton becomes a message (the trials'
camera, the demo's inputs, the left-arm rostest, the stack bench).
"""
import math

import numpy as np

# BODY_18 indices used here (ZED SDK order)
NOSE, NECK, R_SHOULDER, R_ELBOW, R_WRIST, L_SHOULDER, L_ELBOW, L_WRIST = 0, 1, 2, 3, 4, 5, 6, 7
R_HIP, R_KNEE, R_ANKLE, L_HIP, L_KNEE, L_ANKLE, R_EYE, L_EYE, R_EAR, L_EAR = 8, 9, 10, 11, 12, 13, 14, 15, 16, 17

DEFAULT_BODY = {"shoulder_height": 1.42, "upper_arm": 0.30, "forearm": 0.27, "shoulder_half_width": 0.18,
                "hip_height": 0.95}


def body18(abduction_deg, body=None, behind=0.45, side="right"):
    """18 x 3 array of joints [m] in the walker frame for an abduction of abduction_deg of the `side` arm."""
    if side not in ("right", "left"):
        raise ValueError("side must be right or left (got %r)" % (side,))
    b = dict(DEFAULT_BODY)
    if body:
        b.update(body)
    sh, hh, w = b["shoulder_height"], b["hip_height"], b["shoulder_half_width"]
    x = -behind
    hip_w = 0.67 * w
    j = np.zeros((18, 3))
    j[NECK] = (x, 0.0, sh + 0.03)
    j[NOSE] = (x + 0.05, 0.0, sh + 0.20)
    j[R_EYE], j[L_EYE] = (x + 0.07, -0.03, sh + 0.24), (x + 0.07, 0.03, sh + 0.24)
    j[R_EAR], j[L_EAR] = (x + 0.03, -0.07, sh + 0.22), (x + 0.03, 0.07, sh + 0.22)
    j[R_SHOULDER], j[L_SHOULDER] = (x, -w, sh), (x, w, sh)
    j[R_HIP], j[L_HIP] = (x, -hip_w, hh), (x, hip_w, hh)
    j[R_KNEE], j[L_KNEE] = (x, -hip_w, 0.52 * hh), (x, hip_w, 0.52 * hh)
    j[R_ANKLE], j[L_ANKLE] = (x, -hip_w, 0.08), (x, hip_w, 0.08)
    working = (R_SHOULDER, R_ELBOW, R_WRIST, R_HIP, -1.0) if side == "right" else (L_SHOULDER, L_ELBOW, L_WRIST, L_HIP, 1.0)
    hanging = (L_SHOULDER, L_ELBOW, L_WRIST, 1.0) if side == "right" else (R_SHOULDER, R_ELBOW, R_WRIST, -1.0)
    # the impaired arm hangs by the side
    hs, he, hw, out = hanging
    j[he] = j[hs] + (0.0, out * 0.08 * w / 0.18, -b["upper_arm"])
    j[hw] = j[he] + (0.05, 0.0, -b["forearm"])
    ws, we, ww, wh, outwards = working
    j[ws], j[we], j[ww] = arm(j[ws], j[wh], abduction_deg, b["upper_arm"], b["forearm"], outwards)
    return j


def arm(shoulder, hip, abduction_deg, upper_arm=0.30, forearm=0.27, outwards=-1.0):
    """Shoulder, elbow and wrist with the upper arm abducted by abduction_deg from the shoulder->hip line,
    outwards in the frontal plane: towards -y (the user's right, outwards=-1) or +y (the left, outwards=+1)."""
    s = np.asarray(shoulder, dtype=float)
    down = np.asarray(hip, dtype=float) - s
    down /= np.linalg.norm(down)
    lat = np.array([0.0, outwards, 0.0])
    lat -= (lat @ down) * down
    lat /= np.linalg.norm(lat)
    r = math.radians(abduction_deg)
    e = s + upper_arm * (math.cos(r) * down + math.sin(r) * lat)
    w = e + np.array([forearm, 0.0, 0.0])  # forearm forward to the handle
    return s, e, w


def abduction_of(joints, side="right"):
    """The angle the estimator computes [deg], for checking the geometry above."""
    s, e, h = (R_SHOULDER, R_ELBOW, R_HIP) if side == "right" else (L_SHOULDER, L_ELBOW, L_HIP)
    a = joints[e] - joints[s]
    h = joints[h] - joints[s]
    c = float(a @ h / (np.linalg.norm(a) * np.linalg.norm(h)))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def in_frame(joints, transform):
    """joints (N x 3 [m], walker frame) moved by `transform` (a geometry_msgs/Transform, e.g. tf's base_link ->
    camera frame lookup): the same points given in the transform's target frame."""
    from scipy.spatial.transform import Rotation
    q, t = transform.rotation, transform.translation
    return Rotation.from_quat([q.x, q.y, q.z, q.w]).apply(np.asarray(joints, dtype=float)) + np.array([t.x, t.y, t.z])


def skeleton_message(joints, stamp, frame_id, confidence=0.9):
    """A fuzzy_walker/Skeleton of one tracked person (track 1) whose 18 joints [m, in frame_id] are all valid with
    `confidence`, as a camera path publishes it on body/skeleton_raw. The message import waits for the call, so
    the geometry above stays usable without ROS."""
    from fuzzy_walker.msg import Keypoint3D, Skeleton
    m = Skeleton()
    m.header.stamp = stamp
    m.header.frame_id = frame_id
    m.track_id = 1
    for j, p in enumerate(np.asarray(joints, dtype=float)):
        k = Keypoint3D()
        k.position.x, k.position.y, k.position.z = (float(v) for v in p)
        k.confidence, k.valid = confidence, True
        m.keypoints[j] = k
    return m

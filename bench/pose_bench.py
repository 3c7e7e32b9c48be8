#!/usr/bin/env python3
"""pose_detector's cost and its two modes' geometry, on the photographs scikit-image ships (bench/run_all.py runs
it with the project's venv python, which has mediapipe; it prints one JSON object).

1. Milliseconds per frame of MediaPipe Pose for every model complexity the installed wheel ships, as the node runs
   it (video mode: the landmark model on every frame, the detector only when tracking is lost) and with the
   detector on every frame (static mode, the cost after the person is lost), on a 512 x 512 photograph and on the
   same photograph padded to 1280 x 720; the image conversion the node does (cv_bridge to rgb8) is included.
2. The abduction from the world landmarks (camera:=webcam) beside the one from 2D keypoints deprojected on an
   aligned depth image (camera:=rgbd), for every arm whose shoulder, elbow and hip are in the image. The depth image
   is synthetic and flat (a plane 1.5 m away), so the rgbd angle here is the angle in the image plane, and the
   difference is what MediaPipe's monocular depth estimate adds or removes."""
import json
import os
import sys
import time

import numpy as np
from cv_bridge import CvBridge
from skimage import data

import mediapipe
from fuzzy_walker.pose import body18_keypoints, body18_world, segment_angle_deg, shipped_complexities
from fuzzy_walker.pose_detector import landmark_array, rgb_from_image

ARMS = {"right": (2, 3, 8), "left": (5, 6, 11)}  # BODY_18 shoulder, elbow, hip
FX = FY = 500.0
DEPTH = 1.5


def photographs():
    astronaut = data.astronaut()
    camera = np.ascontiguousarray(np.stack([data.camera()] * 3, axis=-1))  # the cameraman, grey -> RGB
    return {"astronaut": astronaut, "cameraman": camera}


def padded(img, w=1280, h=720):
    out = np.zeros((h, w, 3), np.uint8)
    y, x = (h - img.shape[0]) // 2, (w - img.shape[1]) // 2
    out[y:y + img.shape[0], x:x + img.shape[1]] = img
    return out


def as_msg(bridge, img):
    return bridge.cv2_to_imgmsg(img, "rgb8")


def ms_per_frame(complexity, static, msg, bridge, frames):
    with mediapipe.solutions.pose.Pose(static_image_mode=static, model_complexity=complexity) as p:
        for _ in range(5):  # warm-up: the first frames load and size the graph
            p.process(rgb_from_image(msg, bridge))
        t = []
        for _ in range(frames):
            t0 = time.perf_counter()
            p.process(rgb_from_image(msg, bridge))
            t.append(1000.0 * (time.perf_counter() - t0))
    t = np.array(t)
    return {"median": float(np.median(t)), "p90": float(np.percentile(t, 90)), "n": frames}


def deproject(u, v, w, h):
    return np.array([(u - w / 2.0) * DEPTH / FX, (v - h / 2.0) * DEPTH / FY, DEPTH])


def modes_compared(img, complexity):
    with mediapipe.solutions.pose.Pose(static_image_mode=True, model_complexity=complexity) as p:
        r = p.process(img)
    if r.pose_landmarks is None:
        return []
    h, w = img.shape[:2]
    kp = body18_keypoints(landmark_array(r.pose_landmarks), w, h, 0.5)
    pos, _, valid = body18_world(landmark_array(r.pose_world_landmarks), DEPTH, 0.5)
    out = []
    for side, joints in ARMS.items():
        if not all(kp[j, 0] >= 0 and valid[j] for j in joints):
            continue
        s, e, hip = (deproject(kp[j, 0], kp[j, 1], w, h) for j in joints)
        rgbd = segment_angle_deg(s, e, hip)
        world = segment_angle_deg(pos[joints[0]], pos[joints[1]], pos[joints[2]])
        out.append({"arm": side, "rgbd_deg": rgbd, "world_deg": world, "difference_deg": world - rgbd,
                    "visibility": [float(kp[j, 2]) for j in joints]})
    return out


def main():
    frames = int(os.environ.get("FW_BENCH_POSE_FRAMES", "100"))
    bridge = CvBridge()
    photos = photographs()
    shipped = shipped_complexities(os.path.dirname(mediapipe.__file__))
    result = {"mediapipe": mediapipe.__version__, "shipped": shipped, "timing": [], "modes": []}
    for c in shipped:
        for size, img in (("512x512", photos["astronaut"]), ("1280x720", padded(photos["astronaut"]))):
            msg = as_msg(bridge, img)
            for static in (False, True):
                t = ms_per_frame(c, static, msg, bridge, frames)
                t.update(complexity=c, size=size, mode="static (detector every frame)" if static else "video (the node's)")
                result["timing"].append(t)
        for name, img in photos.items():
            for m in modes_compared(img, c):
                m.update(photograph=name, complexity=c)
                result["modes"].append(m)
    json.dump(result, sys.stdout)
    return 0 if shipped else 1


if __name__ == "__main__":
    sys.exit(main())

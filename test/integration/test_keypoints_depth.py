#!/usr/bin/env python3
"""Synthetic scenes with known geometry through the generic 2D + depth input: a BODY_18 skeleton with a known
right-shoulder abduction is projected with a known camera (with and without lens distortion), its depth image
is rendered, and the graph must return the 3D joints within 1 cm and the abduction within 0.5 deg. Also:
undetected joints, depth holes, unsynchronised inputs."""
import math
import sys
import unittest

import numpy as np
import rospy
import rostest
from fuzzy_walker.msg import Abduction, Keypoint2D, Keypoints2D, Skeleton
from sensor_msgs.msg import CameraInfo, Image

from walker_test_util import Collector

W, H = 640, 480
K = (700.0, 0.0, 320.0, 0.0, 705.0, 240.0, 0.0, 0.0, 1.0)
DIST = [-0.12, 0.03, 0.001, -0.0015, 0.0]
CAM_OFFSET = np.array([0.1, 0.0, 1.1])  # static tf base_link -> test_optical (translation only), see the .test
ABDUCTION = 35.0


def skeleton_optical(abduction_deg):
    """BODY_18 in the optical frame (x right, y down, z forward), the user 3 m in front of the camera, so that
    every joint is in the 640 x 480 image."""
    z = 3.0
    j = {0: (0.0, -0.55, z - 0.05), 1: (0.0, -0.40, z), 14: (-0.03, -0.58, z - 0.05), 15: (0.03, -0.58, z - 0.05),
         16: (-0.07, -0.56, z), 17: (0.07, -0.56, z), 2: (-0.18, -0.38, z), 5: (0.18, -0.38, z),
         6: (0.26, -0.10, z), 7: (0.27, 0.12, z - 0.1), 8: (-0.12, 0.10, z), 11: (0.12, 0.10, z),
         9: (-0.12, 0.50, z), 12: (0.12, 0.50, z), 10: (-0.12, 0.90, z), 13: (0.12, 0.90, z)}
    s, h = np.array(j[2]), np.array(j[8])
    down = (h - s) / np.linalg.norm(h - s)
    lateral = np.array([-1.0, 0.0, 0.0])  # the person's right is the camera's left (person faces the camera)
    lateral -= lateral.dot(down) * down
    lateral /= np.linalg.norm(lateral)
    r = math.radians(abduction_deg)
    e = s + 0.30 * (math.cos(r) * down + math.sin(r) * lateral)
    j[3] = tuple(e)
    j[4] = tuple(e + np.array([0.0, 0.1, -0.2]))
    return {k: np.array(v) for k, v in j.items()}


def project(p, distort):
    x, y = p[0] / p[2], p[1] / p[2]
    if distort:
        k1, k2, p1, p2, k3 = DIST
        r2 = x * x + y * y
        radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 ** 3
        x, y = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
    return K[0] * x + K[2], K[4] * y + K[5]


def render(joints, distort, millimetres, holes=()):
    depth = np.zeros((H, W), dtype=np.float32)
    for j, p in joints.items():
        if j in holes:
            continue
        u, v = project(p, distort)
        depth[int(round(v)) - 3:int(round(v)) + 4, int(round(u)) - 3:int(round(u)) + 4] = p[2]
    img = Image(height=H, width=W)
    if millimetres:
        img.encoding, img.step = "16UC1", 2 * W
        img.data = (depth * 1000).round().astype(np.uint16).tobytes()
    else:
        img.encoding, img.step = "32FC1", 4 * W
        img.data = depth.tobytes()
    return img


class KeypointsDepth(unittest.TestCase):
    def setUp(self):
        self.kp_pub = rospy.Publisher("body/keypoints_2d", Keypoints2D, queue_size=5)
        self.depth_pub = rospy.Publisher("camera/depth", Image, queue_size=5)
        self.info_pub = rospy.Publisher("camera/camera_info", CameraInfo, queue_size=5)
        self.skeleton = Collector("body/skeleton", Skeleton)
        self.abduction = Collector("intent/abduction", Abduction)
        rospy.sleep(1.0)

    def send(self, joints, distort=False, millimetres=False, undetected=(), holes=(), depth_delay=0.0):
        stamp = rospy.Time.now()
        kp = Keypoints2D()
        kp.header.stamp, kp.header.frame_id, kp.track_id = stamp, "test_optical", 3
        for j in range(18):
            u, v = project(joints[j], distort)
            kp.keypoints[j] = Keypoint2D(u=u, v=v, confidence=0.0 if j in undetected else 0.9)
        img = render(joints, distort, millimetres, holes)
        img.header.stamp, img.header.frame_id = stamp + rospy.Duration(depth_delay), "test_optical"
        info = CameraInfo(height=H, width=W, K=K, distortion_model="plumb_bob", D=DIST if distort else [0.0] * 5)
        info.header = img.header
        self.info_pub.publish(info)
        self.depth_pub.publish(img)
        self.kp_pub.publish(kp)

    def run_scene(self, distort, millimetres):
        joints = skeleton_optical(ABDUCTION)
        self.skeleton.clear()
        self.abduction.clear()
        for _ in range(10):
            self.send(joints, distort, millimetres)
            rospy.sleep(0.05)
        s = self.skeleton.wait_for(lambda m: True, 5.0)
        self.assertIsNotNone(s, "no skeleton (distort=%s, mm=%s)" % (distort, millimetres))
        worst = 0.0
        for j in range(18):
            self.assertTrue(s.keypoints[j].valid, "joint %d invalid" % j)
            got = np.array([s.keypoints[j].position.x, s.keypoints[j].position.y, s.keypoints[j].position.z])
            worst = max(worst, np.linalg.norm(got - (joints[j] + CAM_OFFSET)))
        self.assertLess(worst, 0.01, "worst joint error %.4f m" % worst)
        a = self.abduction.wait_for(lambda m: m.valid, 3.0)
        self.assertIsNotNone(a)
        self.assertAlmostEqual(a.angle_raw_deg, ABDUCTION, delta=0.5)

    def test_scenes_and_failures(self):
        self.run_scene(distort=False, millimetres=False)
        self.run_scene(distort=True, millimetres=True)

        joints = skeleton_optical(ABDUCTION)
        # an undetected elbow, then a depth hole at the shoulder: the abduction is invalid, never NaN
        for case in ({"undetected": (3,)}, {"holes": (2,)}):
            self.abduction.clear()
            for _ in range(5):
                self.send(joints, **case)
                rospy.sleep(0.05)
            a = self.abduction.wait_for(lambda m: True, 3.0)
            self.assertIsNotNone(a)
            self.assertFalse(a.valid, str(case))
            self.assertFalse(math.isnan(a.angle_raw_deg))

        # depth 5 s off the keypoints (max_sync_skew 0.05 s): never paired, so no skeleton from these inputs.
        # The offset is well beyond the span of the ten sends: with 0.5 s, a send 0.5 s after the first on a busy
        # machine met the first one's depth within the skew, a legitimate pair. A skeleton of the cases above can
        # still arrive late: only those stamped from here on count
        self.skeleton.clear()
        first = rospy.Time.now()
        for _ in range(10):
            self.send(joints, depth_delay=5.0)
            rospy.sleep(0.05)
        rospy.sleep(0.5)
        paired = [m.header.stamp.to_sec() for m in self.skeleton.since(0) if m.header.stamp >= first]
        self.assertEqual(paired, [], "unsynchronised inputs were paired")


if __name__ == "__main__":
    rospy.init_node("test_keypoints_depth")
    rostest.rosrun("fuzzy_walker", "keypoints_depth", KeypointsDepth, sys.argv)

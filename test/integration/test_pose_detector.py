#!/usr/bin/env python3
"""pose_detector on a real photograph (skimage.data.astronaut(), 512 x 512) streamed as camera/image at 10 Hz,
through walker.launch (hil.launch) with camera:=rgbd (pose_detector -> KeypointDepthInput with a synthetic
aligned depth image -> SkeletonFilter -> AbductionEstimator) or camera:=webcam (pose_detector's world landmarks ->
SkeletonFilter -> AbductionEstimator); the mode is the test's ~mode, the images' frame its ~frame (the walker
file's camera optical frame, which is in the walker's URDF).

Checks: nose, neck and both shoulders found at image positions consistent with the photograph; in rgbd their 3D
positions on the synthetic depth; joints MediaPipe does not see come out invalid and finite; every output keeps
the image's stamp; an abduction (or "invalid") per image; and bad input (an empty image, a float image, depth of
another size) gives a warning and no skeleton, after which good frames work again."""
import math
import sys
import unittest

import numpy as np
import rospy
import rostest
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, Image
from skimage import data

from fuzzy_walker.msg import Abduction, Keypoints2D, Skeleton
from walker_test_util import Collector, settle

RATE = 10.0          # [Hz] the simulated camera
DEPTH = 1.5          # [m] the synthetic aligned depth: a flat scene
FX, FY, CX, CY = 500.0, 510.0, 256.0, 250.0
NOSE, NECK, R_SHOULDER, L_SHOULDER = 0, 1, 2, 5
FOUND = {NOSE: "nose", NECK: "neck", R_SHOULDER: "right shoulder", L_SHOULDER: "left shoulder"}
# where the photograph has them [px]: (u_min, u_max, v_min, v_max)
REGIONS = {NOSE: (170, 280, 60, 190), NECK: (170, 260, 200, 300), R_SHOULDER: (40, 190, 180, 320),
           L_SHOULDER: (250, 400, 180, 320)}


class PoseDetector(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.mode = rospy.get_param("~mode")
        cls.optical = rospy.get_param("~frame")
        cls.side = rospy.get_param("profile/side")
        cls.rgb = data.astronaut()
        cls.image_pub = rospy.Publisher("camera/image", Image, queue_size=1)
        cls.depth_pub = rospy.Publisher("camera/depth", Image, queue_size=1)
        cls.info_pub = rospy.Publisher("camera/camera_info", CameraInfo, queue_size=1)
        cls.kp = Collector("body/keypoints_2d", Keypoints2D)
        cls.raw = Collector("body/skeleton_raw", Skeleton)
        cls.abduction = Collector("intent/abduction", Abduction)
        cls.log = Collector("/rosout", Log)
        cls.stamps = set()
        cls.frame = "rgb8"
        cls.depth_size = (512, 512)
        cls.timer = rospy.Timer(rospy.Duration(1.0 / RATE), cls.publish)
        # MediaPipe loads its models once (about a second); wait for the first skeleton
        deadline = rospy.get_time() + 30.0
        while not cls.raw.items and rospy.get_time() < deadline:
            rospy.sleep(0.1)

    @classmethod
    def publish(cls, _event):
        stamp = rospy.Time.now()
        img = Image(height=512, width=512)
        img.header.stamp, img.header.frame_id = stamp, cls.optical
        if cls.frame == "rgb8":
            img.encoding, img.step, img.data = "rgb8", 512 * 3, cls.rgb.tobytes()
        elif cls.frame == "empty":
            img.height = img.width = 0
            img.encoding = "rgb8"
        elif cls.frame == "float":
            img.encoding, img.step, img.data = "32FC1", 512 * 4, np.ones((512, 512), np.float32).tobytes()
        cls.stamps.add(stamp)
        cls.image_pub.publish(img)
        h, w = cls.depth_size
        depth = Image(height=h, width=w, encoding="16UC1", step=2 * w)
        depth.header = img.header
        depth.data = np.full((h, w), int(DEPTH * 1000), np.uint16).tobytes()
        cls.depth_pub.publish(depth)
        info = CameraInfo(height=512, width=512, K=(FX, 0, CX, 0, FY, CY, 0, 0, 1), distortion_model="plumb_bob",
                          D=[0.0] * 5)
        info.header = img.header
        cls.info_pub.publish(info)

    def good_frames(self):
        type(self).frame, type(self).depth_size = "rgb8", (512, 512)

    def test_1_joints_found_where_the_photograph_has_them(self):
        self.good_frames()
        self.assertTrue(self.raw.items, "no skeleton within 30 s of streaming the photograph")
        skeletons = settle(self.raw, 2.0)
        self.assertGreater(len(skeletons), 5)
        if self.mode == "rgbd":
            kps = self.kp.since(0)[-5:]
            self.assertTrue(kps)
            for kp in kps:
                self.assertIn(kp.header.stamp, self.stamps)
                self.assertEqual(kp.header.frame_id, self.optical)
                for j, name in FOUND.items():
                    k = kp.keypoints[j]
                    u0, u1, v0, v1 = REGIONS[j]
                    self.assertGreaterEqual(k.confidence, 0.9, name)
                    self.assertTrue(u0 <= k.u <= u1 and v0 <= k.v <= v1, "%s at (%.0f, %.0f)" % (name, k.u, k.v))
                for k in kp.keypoints:
                    self.assertTrue(all(math.isfinite(x) for x in (k.u, k.v, k.confidence)))
        for s in skeletons:
            self.assertIn(s.header.stamp, self.stamps)  # the capture stamp, not the processing time
            self.assertEqual(s.header.frame_id, self.optical)
            for j, name in FOUND.items():
                self.assertTrue(s.keypoints[j].valid, name)
            for k in s.keypoints:
                p = (k.position.x, k.position.y, k.position.z)
                self.assertTrue(all(math.isfinite(x) for x in p), "NaN in a %s joint" % ("valid" if k.valid else "invalid"))
                if not k.valid:
                    self.assertEqual(p, (0.0, 0.0, 0.0))
            r, l = s.keypoints[R_SHOULDER].position, s.keypoints[L_SHOULDER].position
            width = math.dist((r.x, r.y, r.z), (l.x, l.y, l.z))
            self.assertTrue(0.2 < width < 0.6, "shoulders %.2f m apart" % width)
            self.assertLess(r.x, l.x)  # her right shoulder on the camera's left (x right in the optical frame)
        if self.mode == "rgbd":  # deprojected at the synthetic depth, through the test's K
            last_kp = {kp.header.stamp: kp for kp in self.kp.since(0)}
            checked = 0
            for s in skeletons:
                kp = last_kp.get(s.header.stamp)
                if kp is None:
                    continue
                checked += 1
                for j in FOUND:
                    p, k = s.keypoints[j].position, kp.keypoints[j]
                    self.assertAlmostEqual(p.z, DEPTH, delta=0.002)
                    self.assertAlmostEqual(p.x, (k.u - CX) * DEPTH / FX, delta=0.005)
                    self.assertAlmostEqual(p.y, (k.v - CY) * DEPTH / FY, delta=0.005)
            self.assertGreater(checked, 3)

    def test_2_joints_not_seen_are_invalid_not_nan(self):
        self.good_frames()
        skeletons = settle(self.raw, 1.5)
        self.assertTrue(skeletons)
        if self.mode == "rgbd":
            kps = settle(self.kp, 1.0)
            # the photograph ends at her waist: MediaPipe guesses knees and ankles with low visibility
            unseen = [j for j, k in enumerate(kps[-1].keypoints) if k.u < 0]
            self.assertIn(9, unseen)
            self.assertIn(10, unseen)
            for j in unseen:
                self.assertTrue(0.0 <= kps[-1].keypoints[j].confidence < 0.5)
        s = skeletons[-1]
        hidden = [j for j, k in enumerate(s.keypoints) if not k.valid]
        self.assertIn(9, hidden)   # right knee
        self.assertIn(13, hidden)  # left ankle

    def test_3_an_abduction_or_invalid_per_image(self):
        self.good_frames()
        t0 = rospy.get_time()
        rospy.sleep(3.0)
        out = self.abduction.since(t0)
        raws = self.raw.since(t0)
        # the detector may drop frames on a busy machine (never queue them), but it keeps up at 10 Hz here
        self.assertGreaterEqual(len(raws), 0.5 * 3.0 * RATE, "%d skeletons in 3 s at %g Hz" % (len(raws), RATE))
        self.assertGreaterEqual(len(out), len(raws) - 2)
        for a in out:
            self.assertEqual(a.side, self.side)
            self.assertFalse(math.isnan(a.angle_raw_deg) or math.isnan(a.angle_deg))
        # valid only when the working side's hip and elbow made it through (the photograph shows her hips only
        # in part)
        hip, elbow = (8, 3) if self.side == "right" else (11, 6)
        by_stamp = {s.header.stamp: s for s in raws}
        for a in out:
            s = by_stamp.get(a.header.stamp)
            if s is not None and a.valid:
                self.assertTrue(s.keypoints[hip].valid and s.keypoints[elbow].valid)
            if s is not None and not s.keypoints[hip].valid:
                self.assertFalse(a.valid)

    def bad_input(self, frame, depth_size, warning):
        self.log.clear()
        type(self).frame, type(self).depth_size = frame, depth_size
        rospy.sleep(0.5)  # frames already in flight
        t0 = rospy.get_time()
        rospy.sleep(2.0)
        self.assertEqual(self.raw.since(t0), [], "a skeleton from %s" % warning)
        warnings = [m for m in self.log.since(0) if m.level == Log.WARN and warning in m.msg]
        self.assertTrue(warnings, "no warning containing %r" % warning)
        # and the detector is still there: good frames give skeletons again
        self.good_frames()
        self.assertIsNotNone(self.raw.wait_for(lambda s: s.keypoints[R_SHOULDER].valid and s.header.stamp in self.stamps, 10.0))
        fresh = settle(self.raw, 1.0)
        self.assertTrue(fresh)

    def test_4_empty_image(self):
        self.bad_input("empty", (512, 512), "empty image")

    def test_5_float_image(self):
        self.bad_input("float", (512, 512), "cannot be read as a colour image")

    def test_6_depth_of_another_size(self):
        if self.mode == "rgbd":
            self.bad_input("rgb8", (256, 256), "is not the 512x512 of camera_info")
        else:  # the webcam graph takes no depth: skeletons keep coming whatever the depth topic carries
            type(self).frame, type(self).depth_size = "rgb8", (256, 256)
            self.assertGreater(len(settle(self.raw, 2.0)), 5)
            self.good_frames()


if __name__ == "__main__":
    rospy.init_node("test_pose_detector")
    rostest.rosrun("fuzzy_walker", "test_pose_detector_" + rospy.get_param("~mode"), PoseDetector, sys.argv)

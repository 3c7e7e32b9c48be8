"""The MediaPipe -> BODY_18 mapping (fuzzy_walker.pose) on landmark arrays with known values; the model check on
fake and on the installed MediaPipe package; the one-frame slot; the image conversion's refusals; and MediaPipe
itself on a real photograph (skimage.data.astronaut()), through the same functions the node uses."""
import math
import os
import threading

import numpy as np
import pytest
from cv_bridge import CvBridge
from sensor_msgs.msg import Image

from fuzzy_walker import pose
from fuzzy_walker.pose_detector import ImageRejected, landmark_array, read_params, rgb_from_image


def landmarks(visibility=0.95):
    """(33, 4) with landmark i at x = (i + 1) / 40, y = 1 - (i + 1) / 40, z = i / 100 m, all visible."""
    a = np.zeros((33, 4))
    for i in range(33):
        a[i] = ((i + 1) / 40.0, 1.0 - (i + 1) / 40.0, i / 100.0, visibility)
    return a


def test_every_body18_joint_comes_from_its_mediapipe_landmark():
    w, h = 640, 480
    kp = pose.body18_keypoints(landmarks(), w, h, 0.5)
    assert kp.shape == (18, 3)
    expected = {0: 0, 2: 12, 3: 14, 4: 16, 5: 11, 6: 13, 7: 15, 8: 24, 9: 26, 10: 28, 11: 23, 12: 25, 13: 27,
                14: 5, 15: 2, 16: 8, 17: 7}
    for j, m in expected.items():
        assert kp[j, 0] == pytest.approx((m + 1) / 40.0 * w) and kp[j, 1] == pytest.approx((1 - (m + 1) / 40.0) * h), j
        assert kp[j, 2] == pytest.approx(0.95)
    # the neck is the shoulders' midpoint
    assert kp[1, 0] == pytest.approx((kp[2, 0] + kp[5, 0]) / 2) and kp[1, 1] == pytest.approx((kp[2, 1] + kp[5, 1]) / 2)


def test_hidden_outside_and_nan_landmarks_are_not_detected_and_never_nan():
    a = landmarks()
    a[14, 3] = 0.2              # right elbow hardly visible
    a[13, 0] = 1.3              # left elbow outside the image
    a[0, :] = np.nan            # nose: MediaPipe gave garbage
    a[12, 3] = 0.4              # right shoulder below min_visibility: the neck goes too
    kp = pose.body18_keypoints(a, 640, 480, 0.5)
    assert np.all(np.isfinite(kp))
    for j, conf in ((3, 0.2), (6, 0.95), (0, 0.0), (2, 0.4), (1, 0.4)):
        assert kp[j, 0] == -1.0 and kp[j, 1] == -1.0, j
        assert kp[j, 2] == pytest.approx(conf), j
    assert kp[5, 0] >= 0  # the left shoulder is still there


def test_world_landmarks_become_an_optical_frame_skeleton_at_the_given_distance():
    a = landmarks()
    a[23, 3] = 0.1  # left hip hidden
    pos, conf, valid = pose.body18_world(a, 1.2, 0.5)
    assert pos[2] == pytest.approx([13 / 40.0, 1 - 13 / 40.0, 0.12 + 1.2])  # right shoulder = landmark 12
    assert pos[1] == pytest.approx((pos[2] + pos[5]) / 2) and valid[1]
    assert not valid[11] and np.all(pos[11] == 0.0) and conf[11] == pytest.approx(0.1)
    assert np.all(np.isfinite(pos))
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError):
            pose.body18_world(a, bad, 0.5)
    with pytest.raises(ValueError):
        pose.body18_world(np.zeros((17, 4)), 1.0, 0.5)


def test_segment_angle():
    s = np.zeros(3)
    assert pose.segment_angle_deg(s, (0, 1, 0), (1, 0, 0)) == pytest.approx(90.0)
    assert pose.segment_angle_deg(s, (0, 1, 0), (0, 2, 0)) == pytest.approx(0.0)
    assert math.isnan(pose.segment_angle_deg(s, (0, 0, 0), (1, 0, 0)))


def fake_mediapipe(tmp_path, landmark_models):
    (tmp_path / "modules" / "pose_detection").mkdir(parents=True)
    (tmp_path / "modules" / "pose_landmark").mkdir(parents=True)
    (tmp_path / "modules" / "pose_detection" / "pose_detection.tflite").write_bytes(b"x")
    for name in landmark_models:
        (tmp_path / "modules" / "pose_landmark" / name).write_bytes(b"x")
    return str(tmp_path)


def test_a_model_the_package_does_not_ship_is_refused_by_name(tmp_path):
    d = fake_mediapipe(tmp_path, ["pose_landmark_full.tflite"])
    assert pose.shipped_complexities(d) == [1]
    pose.check_model_complexity(d, 1)
    for c in (0, 2):
        with pytest.raises(pose.ModelUnavailable, match="pose_landmark_%s.tflite.*refuses" % ("lite" if c == 0 else "heavy")):
            pose.check_model_complexity(d, c)
    with pytest.raises(pose.ModelUnavailable, match="one of"):
        pose.check_model_complexity(d, 3)
    os.remove(os.path.join(d, "modules", "pose_detection", "pose_detection.tflite"))
    assert pose.shipped_complexities(d) == []


def test_the_installed_wheel_ships_the_full_model_only():
    import mediapipe  # scripts/setup.sh installs it: a missing one fails here, it is not skipped
    assert pose.shipped_complexities(os.path.dirname(mediapipe.__file__)) == [1]


def test_the_slot_keeps_only_the_newest_frame():
    slot = pose.LatestFrame()
    assert slot.take(0.01) is None
    for f in ("a", "b", "c"):
        slot.put(f)
    assert slot.take(0.01) == "c"
    assert (slot.received, slot.dropped) == (3, 2)
    got = []
    t = threading.Thread(target=lambda: got.append(slot.take(5.0)))
    t.start()
    slot.put("d")
    t.join(5.0)
    assert got == ["d"]
    slot.close()
    assert slot.take(5.0) is None  # closed: returns at once


def image(encoding, w, h, channels, dtype=np.uint8, data=None):
    arr = np.zeros((h, w, channels), dtype=dtype) if data is None else data
    m = Image(width=w, height=h, encoding=encoding, step=w * channels * np.dtype(dtype).itemsize)
    m.data = arr.tobytes()
    return m


def test_images_cv_bridge_reads_are_converted_and_others_refused():
    bridge = CvBridge()
    bgr = np.zeros((4, 6, 3), dtype=np.uint8)
    bgr[..., 0] = 200  # blue
    rgb = rgb_from_image(image("bgr8", 6, 4, 3, data=bgr), bridge)
    assert rgb.shape == (4, 6, 3) and rgb[0, 0, 2] == 200 and rgb[0, 0, 0] == 0
    assert rgb_from_image(image("mono8", 6, 4, 1), bridge).shape == (4, 6, 3)
    with pytest.raises(ImageRejected, match="empty"):
        rgb_from_image(Image(width=0, height=0, encoding="rgb8"), bridge)
    with pytest.raises(ImageRejected, match="encoding"):
        rgb_from_image(image("32FC1", 6, 4, 1, dtype=np.float32), bridge)
    with pytest.raises(ImageRejected, match="encoding"):
        rgb_from_image(image("no_such_encoding", 6, 4, 3), bridge)
    short = image("rgb8", 6, 4, 3)
    short.data = short.data[:-10]
    with pytest.raises(ImageRejected, match="shorter"):
        rgb_from_image(short, bridge)


def test_mediapipe_finds_the_astronaut():
    import mediapipe
    from skimage import data
    img = data.astronaut()  # 512 x 512 RGB: Eileen Collins, head and shoulders, facing the camera
    with mediapipe.solutions.pose.Pose(static_image_mode=True, model_complexity=1) as p:
        result = p.process(img)
    assert result.pose_landmarks is not None
    kp = pose.body18_keypoints(landmark_array(result.pose_landmarks), img.shape[1], img.shape[0], 0.5)
    nose, neck, r_sh, l_sh = kp[0], kp[1], kp[2], kp[5]
    for name, k in (("nose", nose), ("neck", neck), ("right shoulder", r_sh), ("left shoulder", l_sh)):
        assert k[2] >= 0.9 and 0 <= k[0] < 512 and 0 <= k[1] < 512, (name, k)
    # facing the camera: her right shoulder is on the image's left; the nose above the shoulders, between them
    assert r_sh[0] < nose[0] < l_sh[0]
    assert nose[1] < min(r_sh[1], l_sh[1])
    assert abs(r_sh[0] - l_sh[0]) > 100  # the shoulders are ~190 px apart in this photograph
    assert np.all(np.isfinite(kp))


def test_absurd_parameters_are_refused_by_name_never_raised():
    def getter(values):
        return lambda name, default: values.get(name.lstrip("~"), default)
    v, problems = read_params(getter({}))
    assert problems == [] and v["mode"] == "keypoints" and v["model_complexity"] == 1 and v["world_distance"] == 1.5
    bad = {"mode": "depth", "model_complexity": "1", "min_visibility": "high", "min_detection_confidence": float("nan"),
           "min_tracking_confidence": 1.5, "world_distance": True, "frame_id": 3}
    v, problems = read_params(getter(bad))
    for name in bad:
        assert any(p.startswith("~" + name + " ") for p in problems), (name, problems)
    assert len(problems) == len(bad)
    assert read_params(getter({"model_complexity": 2.0}))[1] != []  # an integer, not a float that looks like one
    assert read_params(getter({"world_distance": 0.8, "min_visibility": 0}))[1] == []

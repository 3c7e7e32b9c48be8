"""The virtual one-handed user and the paper's courses, ROS-free.

Units: m, s, rad, N, N m; angles of the shoulder in deg. Frames: the course frame is the walker's pose at the
start of a trial (x forward, y left, yaw counter-clockwise), so a trial never needs the simulated base to be
teleported.
"""
import bisect
import math

import numpy as np

TASKS = ("S", "SL", "SR")  # 5 m straight; 4 m, 90 deg left, 4 m; 4 m, 90 deg right, 4 m
CONTROLLERS = ("CC", "PC")  # conventional admittance (torque only); proposed fuzzy (torque + abduction)


def wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class Course:
    """A polyline path from the start pose, with the 90 deg corner (if any) marking the turn phase."""

    def __init__(self, task, turn_zone=1.0):
        if task == "S":
            self.points = np.array([[0.0, 0.0], [5.0, 0.0]])
        elif task == "SL":
            self.points = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]])
        elif task == "SR":
            self.points = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, -4.0]])
        else:
            raise ValueError("task must be S, SL or SR (got %r)" % (task,))
        self.task = task
        self.turn_zone = turn_zone  # [m] of path either side of the corner that counts as turning
        seg = np.diff(self.points, axis=0)
        self.seg_len = np.hypot(seg[:, 0], seg[:, 1])
        self.seg_dir = seg / self.seg_len[:, None]
        self.cum = np.concatenate([[0.0], np.cumsum(self.seg_len)])
        self.length = float(self.cum[-1])
        self.corner_s = float(self.cum[1]) if len(self.points) > 2 else None
        self._pts = [tuple(map(float, p)) for p in self.points]
        self._dirs = [tuple(map(float, d)) for d in self.seg_dir]
        self._lens = [float(v) for v in self.seg_len]
        self._cum = [float(v) for v in self.cum]

    def project(self, x, y):
        """(progress along the path [m], signed lateral error [m], left positive) of the nearest path point."""
        best = None
        last = len(self.seg_len) - 1
        for i in range(last + 1):  # plain floats: this runs every simulated step
            px, py = self._pts[i]
            ux, uy = self._dirs[i]
            rx, ry = x - px, y - py
            along = rx * ux + ry * uy
            # beyond the last point, keep counting progress so the finish line is crossed
            u = max(0.0, along) if i == last else min(max(along, 0.0), self._lens[i])
            dx, dy = rx - u * ux, ry - u * uy
            dist = math.hypot(dx, dy)
            if best is None or dist < best[0] - 1e-9:
                best = (dist, self._cum[i] + u, ux * dy - uy * dx)
        return best[1], best[2]

    def point_at(self, s):
        s = min(max(s, 0.0), self.length + 5.0)
        i = int(np.searchsorted(self.cum, s, side="right") - 1)
        i = min(max(i, 0), len(self.seg_len) - 1)
        return self.points[i] + (s - self.cum[i]) * self.seg_dir[i]

    def heading_at(self, s):
        i = int(np.searchsorted(self.cum, s, side="right") - 1)
        i = min(max(i, 0), len(self.seg_len) - 1)
        return math.atan2(self.seg_dir[i][1], self.seg_dir[i][0])

    def phase(self, s, turned, state):
        """The direction of movement the paper tabulates, as a small state machine over the trial.

        state is 'before', 'turning' or 'after' (start with 'before'); returns (direction, new state). Turning
        starts `turn_zone` before the corner and lasts until the walker has turned 75 deg towards the new leg,
        or is two turn zones past the corner, whichever comes first, so a walker that cuts the corner still
        has a turn phase."""
        if self.corner_s is None:
            return "S", state
        sign = 1.0 if self.task == "SL" else -1.0
        if state == "before" and s >= self.corner_s - self.turn_zone:
            state = "turning"
        if state == "turning" and (sign * turned >= math.radians(75.0) or s >= self.corner_s + 2 * self.turn_zone):
            state = "after"
        return ("L" if sign > 0 else "R") if state == "turning" else "S", state


def unintended_torque(push_force, handle_offset):
    """Yaw torque [N m] that a forward push on the right handle puts on the sensor.

    The handle is at y = -handle_offset from the sensor's z axis, so r x F = (0, -d, 0) x (F, 0, 0) = (0, 0, d F):
    counter-clockwise, i.e. the walker turns left unless the wrist counters it.
    """
    return handle_offset * push_force


class VirtualUser:
    """One user walking one course with one controller.

    step(t, pose, dt) takes the walker's true pose (x, y, yaw) in the course frame and returns what the user
    does: the forward push and wrist torque on the right handle (hence the handle wrench) and the shoulder
    abduction angle. The user perceives the pose with a reaction delay and steers by pure pursuit:
    - CC: the wrist produces the yaw torque the conventional controller needs, countering the unintended
      torque of the one-handed push (feed-forward learnt from practice) plus an integral correction of the
      yaw-rate error;
    - PC: the user is told the walker reads the shoulder, so the wrist only adds a correction when the walker
      has not turned as wanted for longer than the user's patience; the shoulder follows the intent with
      Table I's means and spreads.
    The shoulder follows the same intent under both controllers (Experiment 1 measures exactly that).
    """

    def __init__(self, params, common, handle_offset, task, controller, seed, posture_offset=0.0, posture_drift=0.0,
                 grip_offset=0.0, read_lever=None, max_wrist=None):
        """posture_offset [deg] and posture_drift [deg/s]: the optional drift of the user's posture after
        calibration (off by default): every abduction mean of Table I moves by posture_offset at the trial's start,
        and on by posture_drift per second of it (the trial runner carries it over a session's trials).
        The scenarios' additions, each off by default (then the user is exactly as before):
        - grip_offset [m]: the hand pushes this much further out from the sensor's axis than the configured grip
          point (handle_offset), so the push's lever arm is handle_offset + grip_offset;
        - read_lever [m]: the lever arm of the push in the torque the controller in force reads, which the CC
          user's learnt feed-forward counters: None is the hand's own (the sensor's torque, CC); under the
          admittance law on the grip torque (CC-grip) it is the residue of a mis-set grip point, grip_offset;
        - max_wrist [N m]: a weaker (or stronger) wrist than common's max_wrist."""
        if controller not in CONTROLLERS:
            raise ValueError("controller must be CC or PC (got %r)" % (controller,))
        if not (math.isfinite(grip_offset) and (read_lever is None or math.isfinite(read_lever))):
            raise ValueError("grip_offset and read_lever are finite [m]")
        if max_wrist is not None and not (math.isfinite(max_wrist) and max_wrist >= 0.0):
            raise ValueError("max_wrist is a finite torque >= 0 [N m] (got %r)" % (max_wrist,))
        self.p = dict(common)
        if max_wrist is not None:
            self.p["max_wrist"] = float(max_wrist)
        self.angle = {k: (float(v[0]), float(v[1])) for k, v in params["angle"].items()}
        self.push = float(params["push_force"])
        self.d = float(handle_offset) + float(grip_offset)  # [m] the push's real lever arm
        self.read_lever = self.d if read_lever is None else float(read_lever)
        self.course = Course(task)
        self.controller = controller
        self.rng = np.random.default_rng(seed)
        self.history = []  # (t, x, y, yaw) for the reaction delay
        self.history_t = []  # their times, for bisection
        self.decision = 0  # -1 turning right, 0 straight, +1 turning left
        self.intent = 0.0  # -1 right .. +1 left, after the shoulder's lag
        self.angle_noise = 0.0  # unit-variance AR(1) state
        self.correction = 0.0  # [N m] integral part of the wrist torque
        self.error_time, self.error_sign = 0.0, 0  # how long a yaw-rate error of one sign has lasted [s]
        self.t0 = None
        self.finished_at = None
        self.finish_width = 1.0  # [m] the finish line either side of the course
        self.phase_state = "before"
        self.gait_phase = self.rng.uniform(0.0, 2.0 * math.pi)
        self.posture_offset, self.posture_drift = float(posture_offset), float(posture_drift)
        self.elapsed = 0.0

    def _delayed(self, t):
        """The pose the user perceives now, and the yaw rate seen over the 0.2 s before it."""
        td = t - self.p["reaction_delay"]
        k = max(bisect.bisect_right(self.history_t, td) - 1, 0)
        t1, x1, y1, yaw1 = self.history[k]
        k0 = max(bisect.bisect_right(self.history_t, t1 - 0.2) - 1, 0)
        t0, _, _, yaw0 = self.history[k0]
        rate = wrap(yaw1 - yaw0) / (t1 - t0) if t1 > t0 else 0.0
        cut = bisect.bisect_right(self.history_t, td - 0.5)
        if cut > 256:  # forget what is older than any look-back, in batches
            del self.history[:cut]
            del self.history_t[:cut]
        return (x1, y1, yaw1), rate

    def step(self, t, pose, dt):
        x, y, yaw = pose
        if self.t0 is None:
            self.t0 = t
        self.history.append((t, x, y, yaw))
        self.history_t.append(t)
        (px, py, pyaw), w_seen = self._delayed(t)
        s_true, lateral = self.course.project(x, y)
        s, _ = self.course.project(px, py)
        if self.finished_at is None and s_true >= self.course.length and abs(lateral) <= self.finish_width:
            self.finished_at = t
        elapsed = self.elapsed = t - self.t0
        ramp = self.p["ramp_time"]
        if self.finished_at is None:
            envelope = min(1.0, elapsed / ramp)
        else:
            envelope = max(0.0, 1.0 - (t - self.finished_at) / ramp)
        gait = 1.0 + self.p["gait_amplitude"] * math.sin(2.0 * math.pi * self.p["gait_frequency"] * elapsed + self.gait_phase)
        push = self.push * envelope * gait
        lean_gait = 1.0 + self.p["lean_gait_amplitude"] * math.sin(
            2.0 * math.pi * self.p["gait_frequency"] * elapsed + self.gait_phase)
        lean = self.p["lean_force"] * envelope * lean_gait

        direction, self.phase_state = self.course.phase(s_true, yaw, self.phase_state)

        # pure pursuit on the delayed pose
        target = self.course.point_at(s + self.p["lookahead"])
        heading_error = wrap(math.atan2(target[1] - py, target[0] - px) - pyaw)
        w_desired = float(np.clip(self.p["heading_gain"] * heading_error, -self.p["max_yaw_rate"], self.p["max_yaw_rate"]))
        if envelope <= 0.0:
            w_desired = 0.0
        # shoulder: the user decides to turn (hysteresis on the wanted yaw rate) and holds the turning posture
        # until the turn is done; the angle follows that decision with a first-order lag, plus AR(1) noise with
        # Table I's spread
        on, off = self.p["intent_yaw_rate"], 0.4 * self.p["intent_yaw_rate"]
        if self.decision == 0 and abs(w_desired) > on:
            self.decision = 1 if w_desired > 0 else -1
        elif self.decision != 0 and self.decision * w_desired < off:
            self.decision = 0
        a = dt / (self.p["intent_lag"] + dt)
        self.intent += a * (self.decision - self.intent)
        phi = math.exp(-dt / self.p["angle_noise_time"])
        self.angle_noise = phi * self.angle_noise + math.sqrt(1.0 - phi * phi) * self.rng.standard_normal()
        abduction = self.abduction_for(self.intent, self.angle_noise)

        # wrist
        tau_u = unintended_torque(push, self.d)
        error = w_desired - w_seen
        # Under PC the wrist is the fallback: it joins in only once a yaw-rate error has outlasted the user's
        # patience (the shoulder gets the first go), and relaxes as soon as the error is gone.
        if abs(error) > self.p["pc_wrist_error"] and (self.error_sign == 0 or error * self.error_sign > 0):
            self.error_time += dt
            self.error_sign = 1 if error > 0 else -1
        else:
            self.error_time, self.error_sign = 0.0, 0
        wrist_active = self.controller == "CC" or self.error_time > self.p["pc_wrist_patience"]
        leak = self.p["correction_leak"] if wrist_active else self.p["pc_wrist_relax"]
        gain = self.p["correction_gain"] if wrist_active else 0.0
        self.correction += dt * (gain * error - self.correction / leak)
        feedforward = 0.0
        if self.controller == "CC":
            feedforward = -unintended_torque(push, self.read_lever) * envelope + self.p["torque_gain"] * w_desired
        proportional = self.p["correction_proportional"] * error if wrist_active else 0.0
        wrist = feedforward + proportional + self.correction + self.p["wrist_noise"] * self.rng.standard_normal()
        wrist = float(np.clip(wrist, -self.p["max_wrist"], self.p["max_wrist"]))
        if envelope <= 0.0:
            wrist = 0.0
            self.correction = 0.0
        return {
            "push_force": push,
            "vertical_load": lean,
            "wrist_torque": wrist,
            "unintended_torque": tau_u,
            "handle_torque": tau_u + wrist,
            "abduction_deg": abduction,
            "intent": self.intent,
            "desired_yaw_rate": w_desired,
            "progress": s_true,
            "path_error": lateral,
            "phase": direction,
            "released": self.finished_at is not None and envelope <= 0.0,
        }

    def abduction_for(self, intent, noise):
        """Shoulder angle [deg] for an intent in [-1, 1] (left positive): Table I means, interpolated spreads."""
        mu_s, sd_s = self.angle["S"]
        side = "L" if intent >= 0.0 else "R"
        mu_t, sd_t = self.angle[side]
        k = abs(intent)
        drift = self.posture_offset + self.posture_drift * self.elapsed
        return drift + mu_s + k * (mu_t - mu_s) + ((1.0 - k) * sd_s + k * sd_t) * noise

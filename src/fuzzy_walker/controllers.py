"""The controller configurations the tools put in force, as FuzzyController.cfg parameters: the paper's
conventional controller (CC), a calibrated fuzzy profile, and the fuzzy variants the simulated Experiment 2
compares (walker_client.reconfigure sets them).
"""
import collections

# CC: the paper's conventional controller, the admittance law on the sensor's torque, no online adaptation
CONVENTIONAL = {"controller": "admittance", "torque_source": "sensor", "adapt_middle": False}
# The torque-only baselines Experiment 2 can run beside the fuzzy variants, with no calibration: CC-grip is the
# same admittance law on the grip torque (HandleStage's, the push's lever arm removed), so a one-handed push no
# longer turns the walker and the wrist steers alone. It credits the grip torque without the posture.
BASELINES = {"CC-grip": dict(CONVENTIONAL, torque_source="grip")}
BASELINE_TEXT = {"CC-grip": "the conventional admittance law on the grip torque (no posture, no calibration)"}
DEFAULT_ABDUCTION_WINDOW = 5  # [skeletons] Abduction.cfg `window`, as walker.launch starts it


def fuzzy_params(profile):
    """The FuzzyController configuration that runs `profile` (calibrate's keys): the paper's rule table unless the
    profile says otherwise, so the rules of an earlier profile never carry over, and the fuzzy law in force.
    The side is not a cfg key: it is the graph's (walker.launch profile/side), checked by the caller; nor are
    the calibration's notes."""
    from fuzzy_walker.cfg.FuzzyControllerConfig import defaults as cfg_defaults
    p = {k: v for k, v in cfg_defaults.items() if k.startswith("rule_")}
    p.update({k: v for k, v in profile.items() if k not in ("side", "notes")})
    p["controller"] = "fuzzy"
    return p


class Variant(collections.namedtuple("Variant", "rule source adapt window turn_time_constant")):
    """A fuzzy controller Experiment 2 can run: the width rule and torque input of its calibration
    (calibration.profile_from), whether the online adaptation is on (FuzzyController.cfg adapt_middle, at its
    defaults), the abduction filter's window [skeletons] (Abduction.cfg `window`) and the smoothing of the
    fuzzy turn rate [s] (FuzzyController.cfg turn_time_constant)."""

    def describe(self):
        return "the %s width rule on the %s torque, adaptation %s, abduction window %d, turn smoothing %g s" % (
            self.rule, self.source, "on" if self.adapt else "off", self.window, self.turn_time_constant)

    def params(self, profile):
        """The FuzzyController configuration of this variant with its calibration `profile`."""
        p = fuzzy_params(profile)
        p["adapt_middle"] = self.adapt
        p["turn_time_constant"] = self.turn_time_constant
        return p


# PC-paper is the paper's law and calibration as published; PC-improved the product's; the rest the ablation
# (each change on its own, all together, and the abduction window's latency / noise trade-off).
_W = DEFAULT_ABDUCTION_WINDOW
VARIANTS = {"PC-paper": Variant("paper", "sensor", False, _W, 0.0),
            "PC-improved": Variant("spread", "grip", False, _W, 0.0),
            "PC-grip": Variant("paper", "grip", False, _W, 0.0),
            "PC-spread": Variant("spread", "sensor", False, _W, 0.0),
            "PC-adapt": Variant("paper", "sensor", True, _W, 0.0),
            "PC-all": Variant("spread", "grip", True, _W, 0.0),
            "PC-improved-w15": Variant("spread", "grip", False, 15, 0.0),
            "PC-improved-t3": Variant("spread", "grip", False, _W, 0.3)}
ABLATION = "CC-grip,PC-paper,PC-grip,PC-spread,PC-adapt,PC-all,PC-improved,PC-improved-w15,PC-improved-t3"
DEFAULT = "CC-grip,PC-paper,PC-improved"  # trial --variants: what the main job compares with CC
# the order of the controllers in the tables and figures: CC, a session's PC, the baselines, then the variants
ORDER = ["CC", "PC"] + list(BASELINES) + list(VARIANTS)


def describe(name):
    """One line on what the Experiment-2 controller `name` (a baseline or a fuzzy variant) is."""
    if name in BASELINES:
        return "%s, %s" % (name, BASELINE_TEXT[name])
    return "%s, the fuzzy law with %s" % (name, VARIANTS[name].describe())


def fuzzy(names):
    """The fuzzy variants among the controller names (the ones a calibration serves)."""
    return [v for v in names if v in VARIANTS]

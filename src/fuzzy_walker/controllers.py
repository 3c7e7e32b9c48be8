"""The controller configurations the tools put in force, as FuzzyController.cfg parameters: the paper's
conventional controller (CC), a calibrated fuzzy profile, and the fuzzy variants the simulated Experiment 2
compares (walker_client.reconfigure sets them).
"""
import collections

# CC: the paper's conventional controller, the admittance law on the sensor's torque, no online adaptation
CONVENTIONAL = {"controller": "admittance", "torque_source": "sensor", "adapt_middle": False}
DEFAULT_ABDUCTION_WINDOW = 5  # [skeletons] Abduction.cfg `window`, as walker.launch starts it


def fuzzy_params(profile):
    """The FuzzyController configuration that runs `profile` (calibrate's keys): the paper's rule table unless the
    profile says otherwise, so the rules of an earlier profile never carry over, and the fuzzy law in force.
    The side is not a cfg key: it is the graph's (walker.launch profile/side), checked by the caller."""
    from fuzzy_walker.cfg.FuzzyControllerConfig import defaults as cfg_defaults
    p = {k: v for k, v in cfg_defaults.items() if k.startswith("rule_")}
    p.update({k: v for k, v in profile.items() if k != "side"})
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
ABLATION = "PC-paper,PC-grip,PC-spread,PC-adapt,PC-all,PC-improved,PC-improved-w15,PC-improved-t3"
# the order of the controllers in the tables and figures: CC, a session's PC, then the variants
ORDER = ["CC", "PC"] + list(VARIANTS)

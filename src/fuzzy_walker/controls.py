"""Driving the running walker graph's controllers through dynamic_reconfigure: shared by the simulated trials
(trial) and the participant sessions (session), so both switch the law and load a profile the same way."""


def reconfigure(params, node="fuzzy_controller", timeout=30.0):
    """Set `params` on `node` and check the configuration in force afterwards has them; RuntimeError naming
    what the node refused (a value outside its cfg range is clamped by the server, so it shows here)."""
    import dynamic_reconfigure.client
    client = dynamic_reconfigure.client.Client(node, timeout=timeout)
    try:
        got = client.update_configuration(params)  # the configuration in force after the call
    finally:
        client.close()
    bad = {k: (v, got.get(k)) for k, v in params.items()
           if (got.get(k) is None or abs(got.get(k) - v) > 1e-6 if isinstance(v, float) else got.get(k) != v)}
    if bad:
        raise RuntimeError("%s refused parameters %s (asked, in force)" % (node, bad))
    return got


def fuzzy_params(profile):
    """The FuzzyController configuration that runs `profile` (calibrate's keys): the paper's rule table unless the
    profile says otherwise, so the rules of an earlier profile never carry over, and the fuzzy law in force.
    The side is not a cfg key: it is the graph's (walker.launch profile/side), checked by the caller."""
    from fuzzy_walker.cfg.FuzzyControllerConfig import defaults as cfg_defaults
    p = {k: v for k, v in cfg_defaults.items() if k.startswith("rule_")}
    p.update({k: v for k, v in profile.items() if k != "side"})
    p["controller"] = "fuzzy"
    return p

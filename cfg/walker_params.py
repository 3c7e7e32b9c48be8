"""Rows that several cfg files share, defined once (as navigation's add_generic_localplanner_params shares its
planners' rows). Each .cfg imports this module from its own folder (the .cfg is run as a script, so cfg/ is on
its path); CMakeLists.txt makes every generated config depend on it.

The speed limits have one range wherever they appear (the controllers and the safety supervisor): a walker's
speed, at most 1 m/s forward and 0.3 m/s in reverse, and at most 90 deg/s of turn.
"""
from dynamic_reconfigure.parameter_generator_catkin import double_t, int_t, str_t

#        name               default  min    max    description
LIMITS = (("max_linear",      0.6,   0.0,   1.0,   "Forward speed limit [m/s]"),
          ("max_reverse",     0.1,   0.0,   0.3,   "Reverse speed limit [m/s] (magnitude)"),
          ("max_angular_dps", 90.0,  0.0,   90.0,  "Turn-rate limit [deg/s]"))


def add_speed_limits(group):
    """max_linear, max_reverse, max_angular_dps: the same names, defaults and ranges in every cfg."""
    for name, default, lo, hi, description in LIMITS:
        group.add(name, double_t, 0, description, default, lo, hi)


def add_admittance(group, linear=True, angular=True):
    """The mass-damper-spring admittances: L(s) (push -> speed) and A(s) (torque -> turn rate)."""
    if linear:
        group.add("linear_mass",       double_t, 0, "Virtual mass m of L(s) [N s^3/m]",                2.0,  0.01, 1000.0)
        group.add("linear_damping",    double_t, 0, "Damping b_l of L(s) [N s^2/m]",                  16.0,  0.01, 1000.0)
        group.add("linear_stiffness",  double_t, 0, "Stiffness k_l of L(s) [N s/m]; DC gain 1/k_l",   32.0,  0.01, 1000.0)
    if angular:
        group.add("angular_inertia",   double_t, 0, "Virtual inertia J of A(s) [N m s^3/rad]",         0.75, 0.01, 1000.0)
        group.add("angular_damping",   double_t, 0, "Damping b_a of A(s) [N m s^2/rad]",               6.0,  0.01, 1000.0)
        group.add("angular_stiffness", double_t, 0, "Stiffness k_a of A(s) [N m s/rad]; DC gain 1/k_a", 6.0, 0.01, 1000.0)


def add_torque_input(gen, group):
    """torque_source and torque_window: which handle torque the steering law reads, and its moving average."""
    source = gen.enum([gen.const("sensor", str_t, "sensor", "yaw torque about the sensor axis, as in the paper"),
                       gen.const("grip", str_t, "grip", "torque of the working hand about its grip (sensor minus r x F)")],
                      "torque input")
    group.add("torque_source", str_t, 0, "Which handle torque the steering law reads (the torque terms are in its "
              "units)", "sensor", edit_method=source)
    group.add("torque_window", int_t, 0, "Moving-average window of the torque [control periods]", 5, 1, 500)


def add_controller(gen, group):
    """Everything core::WalkerController reads (readWalkerControllerParams) and the admittance law's A(s)."""
    add_admittance(group)
    add_torque_input(gen, group)
    add_speed_limits(group)

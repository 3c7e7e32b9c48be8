# A launch ceiling for the safety supervisor and the handle stage's contact test (walker.launch
# safety_ceiling:=<this file>): how far live reconfiguration (rqt_reconfigure, dynparam, any client on the
# walker's network) may loosen each limit for this participant. Read once at start; change it only by
# relaunching. Keys are Safety.cfg's and Handle.cfg's, in their units. Speeds, accelerations, jerk, the deadman
# hold, the timeouts and the overload limits may not go above their ceiling; deadman_force and the decelerations
# may not go below it; the contact test may not go the way that calls a hand held sooner or a release later
# (core/ft/contact.h). A key left out is capped at its value at launch.
#
# This example leaves room to raise a confident participant's speed and turn rate a little during a session;
# the safety defaults themselves (max_linear 0.6 m/s, max_angular_dps 90) are what the supervisor starts with.
max_linear: 0.8          # [m/s]
max_reverse: 0.1         # [m/s]
max_angular_dps: 90.0    # [deg/s] the cfg's maximum
linear_accel: 1.0        # [m/s^2]
angular_accel_dps: 180.0 # [deg/s^2]
deadman_force: 3.0       # [N] (a floor)
deadman_hold: 0.3        # [s]
max_push: 60.0           # [N]
max_load: 250.0          # [N]
contact_hold_effort: 5.0 # [N] (a floor)
contact_release_time: 0.1  # [s]

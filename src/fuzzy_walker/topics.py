"""The topics the tools record and read back, each named once. Absolute names: a bag keeps them so.

A trial's or a session's bag holds the analysis inputs, what the report reads beside them, and the tool's own
marks; the graph's other topics (the raw wrench, the skeletons, the CAN frames) stay out of it.
"""
# the Experiment-1 analysis's inputs (analysis.read_bag), by their role there
ANALYSIS = {"abduction": "/intent/abduction", "handle": "/ft/handle", "odom": "/base/odom"}
HANDLE, ODOM = ANALYSIS["handle"], ANALYSIS["odom"]
# what the report reads beside them: the command the base got, the supervisor's rule, the controller's state
COMMAND = "/cmd/safe"
SAFETY = "/safety/state"
CONTROLLER = "/controller/state"
# the simulation's truth: the virtual user's every step of a trial, and where the base really is
SIM_USER = "/sim/user"
SIM_POSE = "/sim/base_pose"
# a session's marks of each trial's start and end (std_msgs/String, JSON), and the controllers' own command
SESSION_EVENT = "/session/event"
CONTROLLER_COMMAND = "/cmd/vel"
# the participant's body: recorded only when the session is asked to (privacy)
SKELETON = "/body/skeleton"

TRIAL_BAG = [ANALYSIS["abduction"], HANDLE, ODOM, COMMAND, CONTROLLER, SAFETY, SIM_USER, SIM_POSE]
# what a simulated trial's report reads from its bags beside the analysis inputs
TRIAL_REPORT = (SIM_USER, COMMAND, SAFETY, CONTROLLER)
# what a session's report reads from each trial's bag
SESSION_REPORT = (HANDLE, ODOM, COMMAND, SAFETY)


def session_bag(skeleton=False):
    """The topics of a session's bag, the skeletons only when asked for."""
    return [ANALYSIS["abduction"], HANDLE, ODOM, COMMAND, CONTROLLER_COMMAND, CONTROLLER, SAFETY,
            SESSION_EVENT] + ([SKELETON] if skeleton else [])

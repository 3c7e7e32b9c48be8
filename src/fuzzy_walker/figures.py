"""The reports' figures (PNG): heading, wrist torque and path over a trial of each user and controller."""
import os

import numpy as np

from fuzzy_walker.controllers import ORDER
from fuzzy_walker.sim import model

# each controller's colour in every figure
COLOURS = {"CC": "tab:red", "CC-grip": "tab:gray", "PC": "tab:blue", "PC-paper": "tab:blue", "PC-improved": "tab:green",
           "PC-grip": "tab:orange", "PC-spread": "tab:purple", "PC-adapt": "tab:brown", "PC-all": "tab:cyan",
           "PC-improved-w15": "tab:olive", "PC-improved-t3": "tab:pink"}


def plot_task(out_dir, task, per_user, what, source="simulated", user_label="user"):
    """per_user: {user: {controller: trial}} (first repetition). what: heading | torque | path. source: what the
    figure shows, in its title (simulated, or the participant session's)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    users = sorted(per_user)
    fig, axes = plt.subplots(1, len(users), figsize=(3.2 * len(users), 3.0), squeeze=False)
    for ax, u in zip(axes[0], users):
        for c, d in sorted(per_user[u].items(), key=lambda kv: ORDER.index(kv[0]) if kv[0] in ORDER else 99):
            style = COLOURS.get(c, "tab:gray")
            label = {"CC": "conventional (CC)"}.get(c, c)
            if what == "heading":
                ax.plot(d["t"], np.degrees(np.unwrap(d["yaw"])), color=style, label=label)
                ax.set_ylabel("heading [deg]")
            elif what == "torque":
                ax.plot(d["t"], d["wrist"], color=style, label=label, lw=0.8)
                ax.set_ylabel("wrist torque [N m]")
            else:
                ax.plot(d["x"], d["y"], color=style, label=label)
                ax.set_aspect("equal", adjustable="datalim")
                ax.set_ylabel("y [m]")
        if what == "path":
            pts = model.Course(task).points
            ax.plot(pts[:, 0], pts[:, 1], "k--", lw=0.8, label="course")
            ax.set_xlabel("x [m]")
        else:
            ax.set_xlabel("time [s]")
        ax.set_title("%s %s" % (user_label, u))
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle("%s, task %s (%s)" % ({"heading": "Walker heading", "torque": "Wrist torque",
                                         "path": "Path"}[what], task, source), fontsize=10)
    fig.tight_layout()
    name = "%s_%s.png" % (what, task)
    fig.savefig(os.path.join(out_dir, name), dpi=90)
    plt.close(fig)
    return name


def plot_tasks(out_dir, first, tasks, source="simulated", user_label="user"):
    """The heading, torque and path figures of each of `tasks` with trials in first ({task: {user: {controller:
    trial}}}, metrics.Breakdown's), written to out_dir; their file names."""
    return [plot_task(out_dir, task, first[task], what, source, user_label)
            for task in tasks if task in first for what in ("heading", "torque", "path")]

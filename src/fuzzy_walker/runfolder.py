"""The folders the tools write into, and how they write there.

Every run (a simulated trial, one seed of several, a participant's session) gets a new folder of its own under
its root, named by the time it started, and nothing earlier is ever overwritten. What must survive a crash or
a full disk (the session's manifest, its profile and report) is written atomically: a temporary file, fsync,
rename, fsync of the folder, so a reader finds the previous version whole or the new one whole.
"""
import datetime
import os


class RecordingFailed(Exception):
    """The disk or the recorder failed; what was written before stays readable."""


def new_run_folder(root, prefix="", subfolders=()):
    """A new folder under root (made if missing), named [prefix-]YYYYmmdd-HHMMSS[-i], with its subfolders.
    Folder creation is atomic, so two runs started in the same second get different folders."""
    os.makedirs(root, exist_ok=True)
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    name = "%s-%s" % (prefix, stamp) if prefix else stamp
    for i in range(100):
        d = os.path.join(root, name if i == 0 else "%s-%d" % (name, i))
        try:
            os.mkdir(d)
        except FileExistsError:
            continue
        for sub in subfolders:
            os.mkdir(os.path.join(d, sub))
        return d
    raise RuntimeError("cannot create a new folder under %s" % root)


def fsync_dir(path):
    """Make a rename or a new file in the folder `path` durable."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write_atomic(path, text):
    """Write `text` to `path` through a temporary file and a rename: a crash or a full disk leaves the previous
    version whole (RecordingFailed, naming the cause, when the disk refuses)."""
    tmp = path + ".tmp"
    try:
        with open(tmp, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
        fsync_dir(os.path.dirname(os.path.abspath(path)))
    except OSError as e:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise RecordingFailed("cannot write %s: %s" % (path, e.strerror or e))


def free_mb(path):
    """Free space [MB, 10^6 bytes] for an unprivileged writer on the file system of `path`."""
    st = os.statvfs(path)
    return st.f_bavail * st.f_frsize / 1e6

"""The session's record of what happens beside the trials: adverse events (in the manifest at once and on
session/event), notes saved as typed, and the commands a second person sends (session --command, the
session/command service). A part of Session (fuzzy_walker.session_runner), which owns the manifest, keys and
node."""
import datetime
import json

from fuzzy_walker.keys import is_stop

EVENT_TYPES = ("near-fall", "fall", "pain", "fatigue", "device-fault", "other")
SEVERITIES = ("mild", "moderate", "severe")
REMOTE_KEYS = "sekardxqcy"  # the keys a second terminal or the ROS service may send (plus stop)


def now_iso():
    return datetime.datetime.now().isoformat(timespec="seconds")


class SessionEvents:
    """Adverse events, notes and remote commands; needs self.m (Manifest), self.keys, self.attempt,
    self.pending_action, self.events (the session/event publisher), self.String, self.rospy and self.say."""

    def publish(self, event):
        """A mark on session/event (JSON), for the bag and the simulated participant."""
        self.events.publish(self.String(data=json.dumps(event, sort_keys=True)))

    def record_event(self, kind, severity, action, stamp, source):
        """An adverse event: in the manifest (saved at once) and on session/event."""
        a = self.attempt
        e = {"time": now_iso(), "stamp": stamp, "type": kind, "severity": severity, "action": action,
             "trial": a["id"] if a else None, "attempt": a["attempt"] if a else None, "source": source}
        with self.m.lock:
            self.m.data["events"].append(e)
            self.m.save()
        self.publish(dict(e, event="adverse"))
        self.say("session: adverse event recorded: %s, %s, %s" % (kind, severity, action or "-"))

    def adverse_key(self):
        """The event's time at the key, its type and severity by single keys (stop keys still stop); during a trial
        the action taken is asked after the trial, so no line prompt holds the keys while the walker may move."""
        stamp = self.rospy.Time.now().to_sec()
        kind = EVENT_TYPES[int(self.keys.choose("adverse event: " + "  ".join(
            "[%d] %s" % (i + 1, t) for i, t in enumerate(EVENT_TYPES)), "123456", live=False)) - 1]
        sev = SEVERITIES[int(self.keys.choose("severity: [1] mild  [2] moderate  [3] severe", "123", live=False)) - 1]
        if self.attempt is None:
            self.record_event(kind, sev, self.keys.text("action taken:"), stamp, "key")
        else:
            self.record_event(kind, sev, "", stamp, "key")
            self.pending_action.append(self.m.data["events"][-1])

    def ask_pending_actions(self):
        """The action taken for each adverse event of the trial just ended, saved as typed."""
        while self.pending_action:
            e = self.pending_action.pop(0)
            action = self.keys.text("action taken for the %s (%s) during the trial:" % (e["type"], e["severity"]))
            with self.m.lock:
                e["action"] = action
                self.m.save()

    def add_note(self, text):
        """A note to the trial under way or the last one, saved at once."""
        with self.m.lock:
            a = self.attempt or next((x for x in reversed(self.m.data["attempts"]) if x.get("bag")), None)
            if a is None:
                return False
            a["notes"] = "; ".join(x for x in (a.get("notes"), text) if x)
            self.m.save()
        return True

    def command(self, req):
        """session/command: a key (stop keys stop the walker here, first), `note TEXT` or `event TYPE SEVERITY
        ACTION...`, as a second person sends them."""
        from fuzzy_walker.srv import SessionCommandResponse
        words = req.command.strip().split(None, 1)
        if not words:
            return SessionCommandResponse(False, "empty command")
        verb = words[0].lower()
        if verb == "stop" or (len(verb) == 1 and is_stop(verb)):
            self.keys.push("a")
            return SessionCommandResponse(True, "stopped: the walker is disarmed")
        if verb == "note" and len(words) == 2:
            ok = self.add_note(words[1])
            return SessionCommandResponse(ok, "note saved" if ok else "no trial to note yet")
        if verb == "event":
            parts = (words[1] if len(words) == 2 else "").split(None, 2)
            if len(parts) < 2 or parts[0] not in EVENT_TYPES or parts[1] not in SEVERITIES:
                return SessionCommandResponse(False, "event TYPE SEVERITY ACTION: TYPE one of %s, SEVERITY one of %s"
                                              % (", ".join(EVENT_TYPES), ", ".join(SEVERITIES)))
            self.record_event(parts[0], parts[1], parts[2] if len(parts) > 2 else "",
                              self.rospy.Time.now().to_sec(), "remote")
            return SessionCommandResponse(True, "event recorded")
        if len(verb) == 1 and verb in REMOTE_KEYS:
            self.keys.push(verb)
            return SessionCommandResponse(True, "key %s sent" % verb)
        return SessionCommandResponse(False, "unknown command %r (a key of %s, stop, note TEXT, event ...)"
                                      % (req.command, REMOTE_KEYS))

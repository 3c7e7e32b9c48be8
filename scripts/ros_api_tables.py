#!/usr/bin/env python3
"""The dynamic-reconfigure tables of doc/ros_api.md, generated from the cfg files themselves (the generated
Config modules of the built workspace), so that a default, a range or a unit in the doc cannot drift from the cfg.

  scripts/ros_api_tables.py --write   rewrite every table between <!-- cfg:Name --> and <!-- /cfg:Name -->
  scripts/ros_api_tables.py --check   exit 1, naming the table, when one differs (test/python/test_ros_api.py)

Needs the workspace sourced (the Config modules and dynamic_reconfigure on the Python path).
"""
import argparse
import ast
import importlib
import os
import re
import sys

CFGS = ("Safety", "Handle", "FuzzyController", "Admittance", "Abduction")
HERE = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
DOC = os.path.join(HERE, "doc", "ros_api.md")
UNIT = re.compile(r"\[([^\]]+)\]")


def fmt(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return ("%.6g" % v)
    return str(v)


def rows(name):
    """(key, type, default, range, unit, description) per parameter of cfg/<name>.cfg, in the cfg's order."""
    mod = importlib.import_module("fuzzy_walker.cfg.%sConfig" % name)
    desc = mod.config_description
    params = list(desc["parameters"])
    for g in desc["groups"]:
        params += g["parameters"]
    out = []
    for p in params:
        text = p["description"]
        unit = ""
        m = UNIT.search(text)
        if m:
            unit = m.group(1)
            text = (text[:m.start()] + text[m.end():]).replace("  ", " ").strip().rstrip(",;:")
        if p["edit_method"]:
            values = [c["value"] for c in ast.literal_eval(p["edit_method"])["enum"]]
            rng = " \\| ".join(str(v) for v in values)
        elif p["type"] in ("double", "int"):
            rng = "%s – %s" % (fmt(p["min"]), fmt(p["max"]))
        else:
            rng = ""
        out.append((p["name"], p["type"], fmt(p["default"]), rng, unit, text))
    return out


def table(name):
    lines = ["| parameter | type | default | range | unit | meaning |", "|---|---|---|---|---|---|"]
    for key, typ, default, rng, unit, text in rows(name):
        lines.append("| `%s` | %s | %s | %s | %s | %s |" % (key, typ, default, rng, unit, text.replace("|", "\\|")))
    return "\n".join(lines)


def render(doc):
    for name in CFGS:
        start, end = "<!-- cfg:%s -->" % name, "<!-- /cfg:%s -->" % name
        if start not in doc or end not in doc:
            raise SystemExit("doc/ros_api.md has no %s ... %s block" % (start, end))
        i, j = doc.index(start) + len(start), doc.index(end)
        doc = doc[:i] + "\n" + table(name) + "\n" + doc[j:]
    return doc


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", action="store_true")
    g.add_argument("--check", action="store_true")
    a = ap.parse_args(argv)
    with open(DOC) as f:
        doc = f.read()
    new = render(doc)
    if a.write:
        with open(DOC, "w") as f:
            f.write(new)
        return 0
    if new != doc:
        for name in CFGS:
            block = re.escape("<!-- cfg:%s -->" % name) + r"(.*?)" + re.escape("<!-- /cfg:%s -->" % name)
            if re.search(block, doc, re.S).group(1) != re.search(block, new, re.S).group(1):
                print("doc/ros_api.md: the %s.cfg table differs from the cfg: run scripts/ros_api_tables.py --write"
                      % name)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

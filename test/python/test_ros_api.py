"""doc/ros_api.md cannot drift from the code: its dynamic-reconfigure tables are the cfg files' own (regenerated
by scripts/ros_api_tables.py and compared), and every static parameter, topic and service a nodelet's source
declares is named in that nodelet's section."""
import os
import re
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DOC = os.path.join(ROOT, "doc", "ros_api.md")
# nodelet source -> the doc section (its ### heading starts with this); the helpers a nodelet's code lives in with it
NODELETS = {
    "src/nodelets/ft_driver.cpp": "FtDriver",
    "src/nodelets/handle_stage.cpp": "HandleStage",
    "src/ros/handle_stage.cpp": "HandleStage",
    "src/nodelets/zed_body_input.cpp": "ZedBodyInput",
    "src/nodelets/keypoint_depth_input.cpp": "KeypointDepthInput",
    "src/nodelets/skeleton_filter.cpp": "SkeletonFilter",
    "src/nodelets/abduction_estimator.cpp": "AbductionEstimator",
    "src/nodelets/fuzzy_controller.cpp": "FuzzyController",
    "include/fuzzy_walker/ros/controller_nodelet.h": "FuzzyController",
    "src/nodelets/safety_supervisor.cpp": "SafetySupervisor",
    "src/nodelets/ranger_base.cpp": "RangerBase",
    "src/ros/base_interlock.cpp": "RangerBase",
    "src/nodelets/walker_viz.cpp": "WalkerViz",
}
PARAM = re.compile(r'\bpnh\.param(?:<[^>]*>)?\(\s*"([a-z_]+)"')
TOPIC = re.compile(r'\b(?:advertise<[^>]*>|subscribe(?:<[^>]*>)?)\(\s*"([a-z_/]+)"')
SERVICE = re.compile(r'advertiseService\(\s*"([a-z_/]+)"')


def sections():
    text = open(DOC).read()
    out, name = {}, None
    for line in text.splitlines():
        m = re.match(r"^### (\S+)", line)
        if m:
            name = m.group(1)
            out[name] = ""
        elif line.startswith("## "):
            name = None
        elif name:
            out[name] += line + "\n"
    return out


@pytest.mark.parametrize("source", sorted(NODELETS))
def test_every_static_name_of_a_nodelet_is_in_its_section(source):
    path = os.path.join(ROOT, source)
    assert os.path.isfile(path), "%s is gone: update NODELETS" % source
    code = open(path).read()
    section = sections().get(NODELETS[source])
    assert section is not None, "doc/ros_api.md has no section ### %s" % NODELETS[source]
    missing = ["~" + p for p in PARAM.findall(code) if "`~%s`" % p not in section]
    missing += [t for t in TOPIC.findall(code) + SERVICE.findall(code)
                if "`%s`" % t not in section and "`~%s`" % t not in section]  # ~: on the private handle
    assert not missing, "doc/ros_api.md, %s, does not name %s (declared in %s)" % (
        NODELETS[source], ", ".join(sorted(set(missing))), source)


def test_the_dynamic_tables_are_the_cfg_files():
    r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "ros_api_tables.py"), "--check"],
                       capture_output=True, text=True)
    if r.returncode != 0 and "No module named" in r.stderr:
        pytest.skip("needs the built workspace sourced (scripts/run_tests.sh does this): %s" % r.stderr.strip())
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_readme_points_to_the_api_and_stays_short():
    readme = open(os.path.join(ROOT, "README.md")).read()
    assert "doc/ros_api.md" in readme
    assert len(readme.splitlines()) <= 200, "README.md has %d lines (at most 200)" % len(readme.splitlines())


CFG_OF_NODE = {"safety_supervisor": "Safety", "fuzzy_controller": "FuzzyController",
               "admittance_controller": "Admittance", "abduction_estimator": "Abduction", "handle_stage": "Handle"}


@pytest.mark.parametrize("launch", ["walker.launch camera:=zed zed_wrapper:=false", "walker.launch camera:=rgbd", "walker.launch camera:=none",
                                    "demo.launch", "sim_trial.launch"])
def test_every_cfg_value_a_launch_file_sets_is_in_the_cfgs_range(launch):
    """A launch file that sets a dynamic parameter sets a value its cfg accepts (roslaunch's own resolution of the
    files, --dump-params)."""
    import shutil
    import importlib
    import yaml
    if shutil.which("roslaunch") is None or not os.environ.get("ROS_PACKAGE_PATH"):
        pytest.skip("needs the built workspace sourced (scripts/run_tests.sh does this)")
    r = subprocess.run(["roslaunch", "--dump-params", "fuzzy_walker"] + launch.split(), capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    params = yaml.safe_load(r.stdout)
    assert isinstance(params, dict), "roslaunch --dump-params %s gave no parameters: %s" % (launch, r.stderr[-2000:])
    checked = 0
    for key, value in params.items():
        parts = key.strip("/").split("/")
        if len(parts) != 2 or parts[0] not in CFG_OF_NODE:
            continue
        desc = importlib.import_module("fuzzy_walker.cfg.%sConfig" % CFG_OF_NODE[parts[0]]).config_description
        rows = {p["name"]: p for p in desc["parameters"] + [q for g in desc["groups"] for q in g["parameters"]]}
        if parts[1] not in rows:
            continue  # a static parameter (doc/ros_api.md lists those)
        p = rows[parts[1]]
        checked += 1
        if p["type"] in ("double", "int"):
            assert p["min"] <= float(value) <= p["max"], "%s: %s = %s outside %s's [%s, %s]" % (
                launch, key, value, CFG_OF_NODE[parts[0]], p["min"], p["max"])
    assert checked > 0 or launch != "sim_trial.launch", "sim_trial.launch sets the supervisor's timeouts"

"""The repeatability check of the simulated trials (fuzzy_walker.repeat) on hand-made summaries."""
import copy
import json

from fuzzy_walker import repeat


def summary():
    cell = lambda a: {"abs": a, "mean": -a, "sd": 0.1, "n": 100}  # noqa: E731
    return {"users": [1], "controllers": ["CC", "PC-improved"], "not_completed": [],
            "table3": {"1": {"L-CC": cell(2.0), "S-CC": cell(4.0), "R-CC": cell(3.0),
                             "L-PC-improved": cell(1.0), "S-PC-improved": cell(0.4), "R-PC-improved": cell(0.3)}},
            "motion": {"1-S": {"CC": {"err": 0.02}, "PC-improved": {"err": 0.05}},
                       "1-SL": {"CC": {"err": 0.10}, "PC-improved": {"err": 0.12}}}}


def test_identical_runs_agree():
    agree, rows = repeat.compare(summary(), summary())
    assert agree
    assert len([r for r in rows if r[0] == "reduction [%]"]) == 3 and len([r for r in rows if r[0] == "path error [m]"]) == 4
    assert "MET" in repeat.format_check(agree, rows)


def test_a_reduction_or_path_error_beyond_its_tolerance_is_named():
    b = summary()
    b["table3"]["1"]["S-PC-improved"]["abs"] = 0.6  # S: 90 % -> 85 %
    agree, rows = repeat.compare(summary(), b)
    text = repeat.format_check(agree, rows)
    assert not agree and "OUT OF TOLERANCE reduction [%] 1/PC-improved/S" in text and "NOT MET" in text
    b = summary()
    b["table3"]["1"]["S-PC-improved"]["abs"] = 0.5  # 87.5 %: within 3 points
    b["motion"]["1-SL"]["PC-improved"]["err"] = 0.139  # within 0.02 m
    assert repeat.compare(summary(), b)[0]
    b["motion"]["1-SL"]["PC-improved"]["err"] = 0.15
    assert not repeat.compare(summary(), b)[0]


def test_a_figure_only_one_run_has_or_another_refusal_is_a_difference():
    b = copy.deepcopy(summary())
    del b["table3"]["1"]["R-PC-improved"]
    assert not repeat.compare(summary(), b)[0]
    b = summary()
    b["not_completed"] = ["user 1: no PC-improved thresholds"]
    assert not repeat.compare(summary(), b)[0]


def test_the_tool_reads_two_summaries(tmp_path, capsys):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(json.dumps(summary()))
    b.write_text(json.dumps(summary()))
    assert repeat.main([str(a), str(b)]) == 0
    assert "repeatability: MET" in capsys.readouterr().out
    assert repeat.main([str(a)]) == 2
    assert repeat.main([str(a), str(tmp_path / "missing.json")]) == 2

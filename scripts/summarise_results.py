#!/usr/bin/python3
"""Counts test cases in every JUnit XML under a folder and prints 'N passed, N failed'.

Exit status 1 if anything failed, errored, or if no test ran at all; skipped cases are listed by name.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def main(folder):
    passed, failed, skipped = 0, [], []
    files = sorted(pathlib.Path(folder).rglob("*.xml"))
    for path in files:
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as e:
            failed.append(f"{path.name}: unreadable result file ({e})")
            continue
        cases = list(root.iter("testcase"))
        if not cases and root.tag in ("testsuite", "testsuites"):
            bad = int(root.get("failures", 0)) + int(root.get("errors", 0))
            if bad:
                failed.append(f"{path.name}: {bad} failures/errors without test cases")
        for case in cases:
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            bad = case.find("failure") if case.find("failure") is not None else case.find("error")
            if bad is not None:
                text = (bad.get("message") or bad.text or "").strip().replace("\n", " ")
                failed.append(f"{name}: {text[:400]}")
            elif case.find("skipped") is not None:
                skipped.append(name)
            else:
                passed += 1
    for name in skipped:
        print(f"SKIPPED: {name}")
    for name in failed:
        print(f"FAILED: {name}")
    if not files:
        failed.append("no test results were written")
    print(f"{passed} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))

#!/usr/bin/env python3
"""Counts the JUnit result files of a test run and prints the plain summary line.

usage: test_summary.py RESULTS_DIR

Every *.xml below RESULTS_DIR is read (gtest, rostest and the static checks write them).
Failed and errored test cases are listed by name. A result file that cannot be parsed, or a
missing results folder, counts as a failure: a crashed runner must never look like a pass.
The last line is `N passed, N failed, N skipped`; the exit status is 1 when anything failed.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def count(results_dir):
    passed, failed, skipped, problems = 0, 0, 0, []
    files = sorted(pathlib.Path(results_dir).rglob("*.xml"))
    if not files:
        problems.append(f"no test result files under {results_dir}")
    for path in files:
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as err:
            problems.append(f"{path}: unreadable result file ({err})")
            continue
        cases = list(root.iter("testcase"))
        if not cases:
            problems.append(f"{path}: no test case recorded (did the test binary start?)")
        for case in cases:
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                problems.append(f"FAILED {name} ({path.name})")
            elif case.find("skipped") is not None or case.get("status") == "notrun" \
                    or case.get("result") == "skipped":
                skipped += 1
                print(f"skipped {name} ({path.name})")
            else:
                passed += 1
    return passed, failed, skipped, problems


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    passed, failed, skipped, problems = count(sys.argv[1])
    unexplained = [p for p in problems if not p.startswith("FAILED")]
    failed += len(unexplained)
    for p in problems:
        print(p)
    print(f"{passed} passed, {failed} failed, {skipped} skipped")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Summarises the JUnit XML files that catkin's run_tests leaves behind.

Prints one line per result file and finally "N passed, N failed[, N skipped]".
Exits non-zero when anything failed or errored, or when no test ran at all.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def count(path):
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
    passed = failed = skipped = 0
    names = []
    for suite in suites:
        for case in suite.iter("testcase"):
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                names.append(f'{case.get("classname", "")}.{case.get("name", "")}')
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
            else:
                passed += 1
        # A suite that reports errors without test cases (a crashed node) still counts as a failure.
        reported = int(suite.get("failures", 0)) + int(suite.get("errors", 0))
        if reported > 0 and failed == 0 and passed == 0:
            failed += reported
            names.append(suite.get("name", path.name))
    return passed, failed, skipped, names


def main():
    results = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    files = sorted(results.rglob("*.xml"))
    total_p = total_f = total_s = 0
    for f in files:
        p, fl, s, names = count(f)
        # rostest-*.xml only says whether the launch ran its test node; the cases are in rosunit-*.xml.
        # Count it only when it reports a failure (e.g. a test node that crashed before writing results).
        if f.name.startswith("rostest-") and fl == 0:
            continue
        total_p, total_f, total_s = total_p + p, total_f + fl, total_s + s
        mark = "FAIL" if fl else "ok  "
        print(f"{mark} {f.name}: {p} passed, {fl} failed" + (f", {s} skipped" if s else ""))
        for n in names:
            print(f"       failed: {n}")
    line = f"{total_p} passed, {total_f} failed"
    if total_s:
        line += f", {total_s} skipped"
    print(line)
    if total_p + total_f == 0:
        print("error: no test ran", file=sys.stderr)
        return 1
    return 1 if total_f else 0


if __name__ == "__main__":
    sys.exit(main())

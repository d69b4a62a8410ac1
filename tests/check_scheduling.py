#!/usr/bin/env python3
"""Every test of the build has ctest resources (tests/CMakeLists.txt,
"Scheduling"): a real-time slot or cores. A test without them would run
beside the others unplanned. Prints each one that has none; exit 1 then."""
import json
import subprocess
import sys


def unscheduled(tests):
    out = []
    for t in tests:
        # gtest_discover_tests' stand-in for an executable this build did not
        # build (the sanitizer build builds the unit tests only): not a test.
        if t["name"].endswith("_NOT_BUILT"):
            continue
        groups = [p["value"] for p in t.get("properties", []) if p["name"] == "RESOURCE_GROUPS"]
        if not groups:
            out.append(t["name"])
    return out


def main():
    if len(sys.argv) != 2:
        print("usage: check_scheduling.py BUILD_DIR", file=sys.stderr)
        return 2
    listing = subprocess.run(["ctest", "--test-dir", sys.argv[1], "--show-only=json-v1"],
                             capture_output=True, text=True, check=True)
    tests = json.loads(listing.stdout)["tests"]
    missing = unscheduled(tests)
    for name in missing:
        print(f"check_scheduling: {name} has no RESOURCE_GROUPS: give it REALTIME or call "
              "gnep_schedule_tests() at the end of its CMakeLists.txt")
    print(f"check_scheduling: {len(tests)} tests, {len(missing)} without resources")
    return 1 if missing or not tests else 0


if __name__ == "__main__":
    sys.exit(main())

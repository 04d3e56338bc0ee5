#!/usr/bin/env python3
"""Runs every test of the workspace and prints one closing line `N passed, N failed`.

Three kinds, in this order:
  1. pytest over the ROS-free cores, one run per package (src/<pkg>/test/unit), and over the
     tests of the workspace's own scripts (scripts/test: install.sh's torch choice), up to
     SPRING_TEST_JOBS runs at once (default: 2, or 1 on a 1-core machine; they share no ROS);
  2. rostest for every src/<pkg>/test/ros/*.test (each starts its own master on a free port),
     one at a time (SPRING_ROSTEST_JOBS=2: the light ones beside the others, on a bigger machine);
     a file of RERUN_ONCE (a known race, named with its reason) that fails runs once more, and
     the summary names it with its first failure;
  3. pytest over the full-stack tests in tests/ (their conftest starts a roscore and launch files).
Results (JUnit XML) go to test_results/. Exit status 0 only when everything passed.

Usage: scripts/run_tests.py [FILTER ...]   (a FILTER is a substring of the test file's path)
"""

from __future__ import annotations

import argparse
import concurrent.futures
import os
import queue
import shutil
import subprocess
import sys
import threading
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "test_results"
ROSTEST_TIMEOUT_S = 420
REASON_LINES = 12  # lines of each failure's message repeated in the closing summary
# unit runs that take longest (s, on a 2-core machine), started first
SLOW_UNITS = {"unit:rl_nav": 80, "unit:gesture_generation": 60, "unit:social_mpc_nav": 50,
              "unit:interaction_manager": 25}
SLOW_ROSTESTS = {"nav_people.test": 140, "gesture_server.test": 120, "gaze.test": 90,
                 "co_speech.test": 65, "say_gestures.test": 63, "interaction_manager.test": 55,
                 "rl_navigate.test": 52}  # the same for the rostests
# rostests light on the CPU: they run one after the other beside the rest (run_rostests_at_once)
LIGHT_ROSTESTS = {"people.test", "people_fake_ari.test", "timeline_hold.test", "monitor.test",
                  "camera.test",
                  "check_robot_fake.test", "check_robot_missing.test", "fake_ari.test",
                  "conversation_gaze.test"}
# rostests that check the fake ARI's motion against time: run last, with nothing beside them
MOTION_ROSTESTS = {"co_speech.test", "say_gestures.test", "gesture_server.test",
                   "gesture_pal_motions.test", "gesture_reject.test"}
# rostests run a second time, on a fresh master, when they fail: a known race in them, named
# here, not yet removed. The summary names every rerun and the first run's failure.
RERUN_ONCE = {
    # test_02 joins g1 while p7 walks in from the corridor; where p7 is when the approach pose is
    # chosen (beside the pose, or hiding p3 from the camera) moved the pose 0.5-0.6 m off the
    # ring of the three members in 2 of 5 runs on a loaded 2-core machine
    "nav_waiting_room.test",
    # PAL's start_ari, the first motion after start-up, never reached the fake ARI's right arm
    # (CI, twice, before the gesture server's resend of a trajectory not taken up); not
    # reproduced in 12 runs on a loaded machine, the cause not found. (gesture_reject's lost
    # first goal, once listed here, was the server refusing a goal that came before its first
    # /joint_states: it now waits joint_state_wait_s for them; 25 runs passed since.)
    "gesture_pal_motions.test",
}


@dataclass
class Tally:
    passed: int = 0
    failed: int = 0
    skipped: int = 0
    failures: list[str] = field(default_factory=list)
    reasons: dict[str, str] = field(default_factory=dict)  # failure name -> why, for the summary
    reruns: dict[str, str] = field(default_factory=dict)  # rerun file -> its first failure

    def add_junit(self, path: Path, label: str) -> int:
        """Adds the test cases of a JUnit XML file; returns how many it held."""
        try:
            root = ET.parse(path).getroot()
        except (ET.ParseError, OSError) as err:
            self.fail(f"{label}: unreadable results {path.name}: {err}")
            return 0
        cases = list(root.iter("testcase"))
        for case in cases:
            name = f"{label}::{case.get('classname', '')}.{case.get('name', '')}"
            problem = case.find("failure")
            problem = problem if problem is not None else case.find("error")
            if problem is not None:
                # pytest gives a message attribute; rosunit only the text
                self.fail(name, problem.get("message") or problem.text or "")
            elif case.find("skipped") is not None:
                self.skipped += 1
            else:
                self.passed += 1
        return len(cases)

    def fail(self, name: str, reason: str = "") -> None:
        self.failed += 1
        self.failures.append(name)
        if reason.strip():
            self.reasons[name] = reason.strip()


def excerpt(text: str, lines: int = REASON_LINES) -> str:
    """A failure's first line (the message) and its last lines, indented, for the summary."""
    all_lines = text.splitlines()
    kept = all_lines if len(all_lines) <= lines else [all_lines[0], "..."] + all_lines[1 - lines:]
    return "\n".join("    " + line[:200] for line in kept)


def selected(paths: list[Path], filters: list[str]) -> list[Path]:
    if not filters:
        return paths
    return [p for p in paths if any(f in str(p.relative_to(ROOT)) for f in filters)]


def pytest_command(paths: list[Path], xml: Path) -> list[str]:
    xml.parent.mkdir(parents=True, exist_ok=True)
    xml.unlink(missing_ok=True)  # never count a previous run's results
    return [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
            f"--junitxml={xml}", "-o", "junit_family=xunit1", *map(str, paths)]


def run_pytest(paths: list[Path], xml: Path, tally: Tally, label: str) -> None:
    if not paths:
        return
    print(f"\n=== pytest: {label} ({len(paths)} paths)", flush=True)
    rc = subprocess.call(pytest_command(paths, xml), cwd=ROOT)
    count_pytest(rc, xml, tally, label)


def run_pytests_at_once(runs: list[tuple[list[Path], Path, str]], tally: Tally) -> None:
    """Several pytest runs, ``SPRING_TEST_JOBS`` at a time; each one's output is printed whole
    when it ends, so that the outputs do not interleave."""
    jobs = jobs_from("SPRING_TEST_JOBS")

    def one(paths: list[Path], xml: Path) -> tuple[int, str, float]:
        start = time.monotonic()
        done = subprocess.run(pytest_command(paths, xml), cwd=ROOT, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
        return done.returncode, done.stdout, time.monotonic() - start

    runs = [r for r in runs if r[0]]
    print(f"\n=== pytest: {len(runs)} unit runs, {jobs} at a time", flush=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(one, paths, xml): (paths, xml, label) for paths, xml, label in runs}
        for future in concurrent.futures.as_completed(futures):
            paths, xml, label = futures[future]
            rc, output, took = future.result()
            print(f"\n=== pytest: {label} ({len(paths)} paths, {took:.0f} s)\n{output}", end="",
                  flush=True)  # fmt: skip
            count_pytest(rc, xml, tally, label)


def count_pytest(rc: int, xml: Path, tally: Tally, label: str) -> None:
    failed_before = tally.failed
    if xml.exists():
        tally.add_junit(xml, label)
    if rc in (2, 3, 4):  # interrupted (e.g. a collection error), internal or usage error
        tally.fail(f"{label}: pytest exited {rc} before running every test (see its output above)")
    elif rc not in (0, 5) and tally.failed == failed_before:
        tally.fail(f"{label}: pytest exited {rc} (see its output above)")


def jobs_from(variable: str) -> int:
    """How many runs at once: ``variable`` if set, else 2 (1 on a 1-core machine)."""
    return int(os.environ.get(variable, "0")) or min(2, os.cpu_count() or 1)


def run_rostests_at_once(test_files: list[Path], tally: Tally) -> None:
    """The rostests one at a time (default), or with ``SPRING_ROSTEST_JOBS=2`` in two lanes: the
    light ones (``LIGHT_ROSTESTS``) one after the other beside the rest, which run the longest
    first and the motion tests (``MOTION_ROSTESTS``) last, once the light lane is over. Each
    rostest starts its own master on a free port, so they share only the CPU; but on 2 cores the
    real-time checks did not hold: with all two at a time a wave's arm lagged its trajectory by
    0.14 rad (the gesture test allows 0.1), and with two lanes the gaze's compensation of a
    turning base reached 10.8 deg (the gaze test allows 10). Each one's output is printed whole
    when it ends."""
    if not test_files:
        return
    lanes = int(os.environ.get("SPRING_ROSTEST_JOBS", "1"))
    light = [f for f in test_files if f.name in LIGHT_ROSTESTS and lanes > 1]
    heavy = sorted((f for f in test_files if f not in light),
                   key=lambda f: (f.name in MOTION_ROSTESTS, -SLOW_ROSTESTS.get(f.name, 0)))
    print(f"\n=== rostest: {len(test_files)} files, {len(light)} of them beside the others",
          flush=True)  # fmt: skip
    done: queue.Queue = queue.Queue()

    def lane(files: list[Path]) -> None:
        for f in files:
            label, rc, output, took, out_dir = run_rostest(f)
            if rc != 0 and f.name in RERUN_ONCE:
                lines = output.splitlines()  # rosunit: "[case][FAILURE]", then the message
                failures = [text for i, line in enumerate(lines)
                            if "][FAILURE]" in line or "][ERROR]" in line
                            for text in lines[i:i + 2]]  # fmt: skip
                tally.reruns[label] = "\n".join(failures[:REASON_LINES]) or f"exit {rc}"
                first_rc = rc
                label, rc, again, took_again, out_dir = run_rostest(f)
                output = (f"{output}\n=== {label} failed (exit {first_rc}): run again on a fresh "
                          f"master (RERUN_ONCE)\n{again}")
                took += took_again
            done.put((label, rc, output, took, out_dir))

    threads = [threading.Thread(target=lane, args=(files,), daemon=True)
               for files in (heavy, light) if files]  # fmt: skip
    for thread in threads:
        thread.start()
    for _ in test_files:
        label, rc, output, took, out_dir = done.get()
        print(f"\n=== rostest {label}\n{output}", end="", flush=True)
        count_rostest(label, rc, took, out_dir, tally)


def run_rostest(test_file: Path) -> tuple[str, int | None, str, float, Path]:
    """Runs one rostest: (label, exit status or None on timeout, output, seconds, results)."""
    package = test_file.parents[2].name
    out_dir = RESULTS / "rostest" / package / test_file.stem
    shutil.rmtree(out_dir, ignore_errors=True)
    out_dir.mkdir(parents=True)
    start = time.monotonic()
    cmd = ["rostest", "--results-base-dir", str(out_dir), package, test_file.name]
    try:
        done = subprocess.run(cmd, cwd=ROOT, timeout=ROSTEST_TIMEOUT_S, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, errors="replace")  # fmt: skip
        rc, output = done.returncode, done.stdout
    except subprocess.TimeoutExpired as err:
        rc, output = None, (err.output or b"").decode(errors="replace")
    return f"{package}/{test_file.name}", rc, output, time.monotonic() - start, out_dir


def count_rostest(label: str, rc: int | None, took: float, out_dir: Path, tally: Tally) -> None:
    failed_before = tally.failed
    counted = 0
    for xml in sorted(out_dir.rglob("rosunit-*.xml")):
        counted += tally.add_junit(xml, label)
    print(f"--- {label}: exit {rc}, {counted} test cases, {took:.0f} s", flush=True)
    if rc is None:
        tally.fail(f"{label}: timed out after {ROSTEST_TIMEOUT_S} s")
    elif rc != 0 and counted == 0:
        tally.fail(f"{label}: rostest exited {rc} without results (a test node did not start?)")
    elif rc != 0 and tally.failed == failed_before:
        tally.fail(f"{label}: rostest exited {rc} (see {out_dir.relative_to(ROOT)})")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("filters", nargs="*", help="substrings of test file paths to run")
    args = parser.parse_args()
    os.environ.setdefault("ROS_HOME", str(ROOT / ".ros"))
    # the compiled MPC solvers, shared by the test processes (social_mpc_nav.mpc), kept in .ros
    os.environ.setdefault("SPRING_JAX_CACHE", str(Path(os.environ["ROS_HOME"]) / "jax_cache"))
    os.environ.setdefault("ROS_IP", "127.0.0.1")
    RESULTS.mkdir(exist_ok=True)
    started = time.monotonic()
    tally = Tally()

    # one pytest per package: each has its own conftest.py and may reuse test file names
    units = []
    for package in sorted(p.parents[1] for p in ROOT.glob("src/*/test/unit")):
        unit = selected(sorted((package / "test" / "unit").glob("test_*.py")), args.filters)
        units.append((unit, RESULTS / f"pytest-unit-{package.name}.xml", f"unit:{package.name}"))
    if not any(paths for paths, _, _ in units) and not args.filters:
        tally.fail("unit: no test file found under src/*/test/unit")
    scripts = selected(sorted((ROOT / "scripts" / "test").glob("test_*.py")), args.filters)
    units.append((scripts, RESULTS / "pytest-unit-scripts.xml", "unit:scripts"))
    # the longest first, so that the runs at once end about together
    units.sort(key=lambda u: -SLOW_UNITS.get(u[2], 0))
    run_pytests_at_once(units, tally)
    run_rostests_at_once(selected(sorted(ROOT.glob("src/*/test/ros/*.test")), args.filters), tally)
    stack = selected(sorted(ROOT.glob("tests/test_*.py")), args.filters)
    run_pytest(stack, RESULTS / "pytest-stack.xml", tally, "stack")

    took = time.monotonic() - started
    print(f"\n=== {took:.0f} s in all; results in {RESULTS.relative_to(ROOT)}/")
    for label, reason in tally.reruns.items():
        print(f"RERUN {label}: failed once, counted as its second run (RERUN_ONCE); first run:")
        print(excerpt(reason))
    for name in tally.failures:
        print(f"FAILED {name}")
        if name in tally.reasons:
            print(excerpt(tally.reasons[name]))
    if tally.passed + tally.failed == 0:
        print("no test matched", args.filters)
        return 1
    closing = f"{tally.passed} passed, {tally.failed} failed"
    if tally.skipped:
        closing += f", {tally.skipped} skipped"
    print(closing)
    return 0 if tally.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

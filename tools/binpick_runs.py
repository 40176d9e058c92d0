#!/usr/bin/python3
"""Seeded bins of graphs/binpick_ur10e.yaml: how many parts end up where they belong (the screws
standing head down in the pattern, the lighter and the pen lying head to +x in the tray), per bin
and over all bins, as a markdown table (docs/setups/binpick_ur10e.md).

  tools/binpick_runs.py [--build build] [--seeds 20] [--first-seed 1] [--frames 2000]
                        [--set KEY=VALUE ...] [--out DIR]

Each run: `graspflow run graphs/binpick_ur10e.yaml --set seed=S --set pose_jitter=0.03
--set yaw_jitter=180 --set camera.count=FRAMES` (the scene's 8 parts, 6 screws, a lighter and a
marker pen, moved by up to 3 cm and turned at random; 2000 frames at 5 Hz are 400 s of the
cell), its report JSON and log kept under DIR. The table counts per bin the parts placed right,
those placed wrong (head up, head the wrong way), the picks that closed on two parts and were
dropped back, and the parts given up on the station (station_timeout).
"""
import argparse
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(build, seed, frames, sets, out):
    report = os.path.join(out, "bin_%02d.json" % seed)
    cmd = [os.path.join(build, "bin", "graspflow"), "run", os.path.join(HERE, "graphs", "binpick_ur10e.yaml"),
           "--report", report, "--set", "seed=%d" % seed, "--set", "pose_jitter=0.03", "--set", "yaw_jitter=180",
           "--set", "camera.count=%d" % frames]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    with open(os.path.join(out, "bin_%02d.log" % seed), "w") as f:
        f.write(p.stdout)
    if p.returncode != 0:
        tail = p.stdout.strip().splitlines()[-1] if p.stdout.strip() else "exit %d" % p.returncode
        return None, tail
    with open(report) as f:
        metrics = json.load(f)["metrics"]
    log = p.stdout
    where = re.findall(r"^  (\S+): (placed, head down|placed, head UP|laid in the tray, head right|"
                       r"laid in the tray, head WRONG|not placed)", log, re.M)
    return {
        "parts": int(metrics["parts"]["mean"]),
        "right": int(metrics["parts_placed_head_down"]["mean"]),
        "placed": int(metrics["parts_placed"]["mean"]),
        "dropped_back": log.count("not picked: the gripper closed at"),
        "timeouts": log.count("no target of the part on the station"),
        "not_placed": [part for part, state in where if state == "not placed"],
        "wrong": [part for part, state in where if state in ("placed, head UP", "laid in the tray, head WRONG")],
    }, None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(HERE, "build"))
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--frames", type=int, default=2000)
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE added to every run")
    ap.add_argument("--out", default="binpick_runs")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows, total, right, failed = [], 0, 0, 0
    print("| bin (seed) | parts | placed right | placed wrong | not placed | two parts taken, dropped back | given up on the station |")
    print("|---|---|---|---|---|---|---|")
    sys.stdout.flush()
    for seed in range(a.first_seed, a.first_seed + a.seeds):
        r, err = run(a.build, seed, a.frames, a.set, a.out)
        if r is None:
            failed += 1
            print("| %d | run failed: %s | | | | | |" % (seed, err))
            continue
        total += r["parts"]
        right += r["right"]
        print("| %d | %d | %d | %s | %s | %d | %d |" % (seed, r["parts"], r["right"], ", ".join(r["wrong"]) or "-",
                                                      ", ".join(r["not_placed"]) or "-", r["dropped_back"], r["timeouts"]))
        sys.stdout.flush()
    if total:
        print("\nover %d bins: %d of %d parts placed right (%.1f %%)%s" %
              (a.seeds - failed, right, total, 100.0 * right / total, "; %d runs failed" % failed if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

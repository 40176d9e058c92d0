#!/usr/bin/python3
"""Seeded bins of graphs/binpick_ur10e.yaml: how many parts end up where they belong (the screws
standing head down in the pattern, the lighter and the pen lying head to +x in the tray), per bin
and over all bins, as a markdown table (docs/setups/binpick_ur10e.md).

  tools/binpick_runs.py [--build build] [--seeds 20] [--first-seed 1] [--frames 2000]
                        [--set KEY=VALUE ...] [--out DIR] [--tabulate]

Each run: `graspflow run graphs/binpick_ur10e.yaml --set seed=S --set pose_jitter=0.03
--set yaw_jitter=180 --set wrist.count=FRAMES` (the scene's 8 parts, 6 screws, a lighter and a
marker pen, moved by up to 3 cm and turned at random; 2000 frames at 5 Hz are 400 s of the
cell), its report JSON and log kept under DIR. The table counts per bin the parts placed right,
those placed wrong (head up, head the wrong way), the picks that closed on two parts and were
dropped back, the parts given up on the station (station_timeout), and whether the run went to
its end or the cell stopped (an arm error: what was not placed by then counts as not placed).
Then where the parts not placed right ended up, and the perception's per-frame figures.
--tabulate prints the tables of runs already under DIR without running them.
"""
import argparse
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(build, seed, frames, sets, out):
    """Runs one bin; its report JSON and log go under `out`."""
    cmd = [os.path.join(build, "bin", "graspflow"), "run", os.path.join(HERE, "graphs", "binpick_ur10e.yaml"),
           "--report", os.path.join(out, "bin_%02d.json" % seed), "--set", "seed=%d" % seed,
           "--set", "pose_jitter=0.03", "--set", "yaw_jitter=180", "--set", "wrist.count=%d" % frames]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    with open(os.path.join(out, "bin_%02d.log" % seed), "w") as f:
        f.write(p.stdout)
        f.write("\nexit %d\n" % p.returncode)


def summary(seed, out):
    """One bin's counts from its files; `stopped` is the error that ended a run early (the parts
    not placed by then count as not placed), None when it ran to its end."""
    try:
        with open(os.path.join(out, "bin_%02d.log" % seed)) as f:
            log = f.read()
        with open(os.path.join(out, "bin_%02d.json" % seed)) as f:
            metrics = json.load(f)["metrics"]
    except (OSError, ValueError, KeyError) as e:
        return None, str(e)
    if "parts" not in metrics:
        return None, "no placement_outcome in the report"
    errors = re.findall(r"^graspflow: error: .*?failed at timestamp (\d+): (.*)$", log, re.M)
    stopped = None
    if errors:
        t, why = errors[-1]
        stopped = "at %.1f s: %s" % (int(t) * 1e-9, why.split(";")[0].split(" within")[0])
    where = re.findall(r"^  (\S+): (placed, head down|placed, head UP|laid in the tray, head right|"
                       r"laid in the tray, head WRONG|not placed)", log, re.M)
    return {
        "parts": int(metrics["parts"]["mean"]),
        "right": int(metrics["parts_placed_head_down"]["mean"]),
        "dropped_back": log.count("not picked: the gripper closed at"),
        "timeouts": log.count("no target of the part on the station"),
        "not_placed": [part for part, state in where if state == "not placed"],
        "wrong": [part for part, state in where if state in ("placed, head UP", "laid in the tray, head WRONG")],
        "stopped": stopped,
    }, None


def where_not_right(seeds, out):
    """Where the parts not placed right ended up, over the runs' logs (placement_outcome's lines),
    and the perception's per-frame figures from their reports."""
    where, near, oriented, blocked = {}, {"another part's centre within 40 mm": 0, "alone": 0}, [], []
    line = re.compile(r"^  (\S+): (placed, head down|placed, head UP|laid in the tray, head right|"
                      r"laid in the tray, head WRONG|not placed) at \((-?\d+), (-?\d+), (-?\d+)\)", re.M)
    for seed in seeds:
        try:
            with open(os.path.join(out, "bin_%02d.log" % seed)) as f:
                parts = [(p, st, int(x), int(y), int(z)) for p, st, x, y, z in line.findall(f.read())]
            with open(os.path.join(out, "bin_%02d.json" % seed)) as f:
                m = json.load(f)["metrics"]
        except (OSError, ValueError, KeyError):
            continue
        oriented.append((m.get("orientation_found") or {}).get("mean", 0))
        blocked.append((m.get("grasp_targets_blocked") or {}).get("mean", 0))
        in_bin = [q for q in parts if 420 <= q[2] <= 780 and -380 <= q[3] <= -120]  # the bin's inner floor, mm
        for p, st, x, y, z in parts:
            if st in ("placed, head down", "laid in the tray, head right"):
                continue
            if st != "not placed":
                kind = "placed the wrong way"
            elif (p, st, x, y, z) in in_bin:
                kind = "in the bin, sunk in its floor" if z < 810 else "in the bin, lying, never picked"
                if z >= 810:
                    d = min([((x - q[2]) ** 2 + (y - q[3]) ** 2) ** 0.5 for q in in_bin if q[0] != p] or [1e9])
                    near["another part's centre within 40 mm" if d < 40 else "alone"] += 1
            elif 520 <= x <= 680 and 40 <= y <= 200:
                kind = "on the station"
            elif 270 <= x <= 430 and 330 <= y <= 470:
                kind = "at the pattern, not standing in a socket"
            elif 460 <= x <= 640 and 300 <= y <= 490:
                kind = "at the tray, outside a lane"
            elif z < 700:
                kind = "off the table"
            else:
                kind = "elsewhere on the table"
            where[kind] = where.get(kind, 0) + 1
    print("\n| where the parts not placed right are | parts |\n|---|---|")
    for kind, n in sorted(where.items(), key=lambda kv: -kv[1]):
        print("| %s | %d |" % (kind, n))
    print("\nnever picked: %s" % ", ".join("%d %s" % (n, k) for k, n in near.items()))
    if oriented:
        print("per frame: %.0f %% of the detections oriented, %.2f oriented parts skipped for their jaws' sweep" %
              (100 * sum(oriented) / len(oriented), sum(blocked) / len(blocked)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(HERE, "build"))
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--frames", type=int, default=2000)
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE added to every run")
    ap.add_argument("--out", default="binpick_runs")
    ap.add_argument("--tabulate", action="store_true", help="only print the table of the runs already under --out")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    total, right, stopped, missing = 0, 0, 0, 0
    print("| bin (seed) | parts | placed right | placed wrong | not placed | two parts taken, dropped back | "
          "given up on the station | run |")
    print("|---|---|---|---|---|---|---|---|")
    sys.stdout.flush()
    for seed in range(a.first_seed, a.first_seed + a.seeds):
        if not a.tabulate:
            run(a.build, seed, a.frames, a.set, a.out)
        r, err = summary(seed, a.out)
        if r is None:
            missing += 1
            print("| %d | no result: %s | | | | | | |" % (seed, err))
            continue
        total += r["parts"]
        right += r["right"]
        stopped += r["stopped"] is not None
        print("| %d | %d | %d | %s | %s | %d | %d | %s |" %
              (seed, r["parts"], r["right"], ", ".join(r["wrong"]) or "-", ", ".join(r["not_placed"]) or "-",
               r["dropped_back"], r["timeouts"], "stopped " + r["stopped"] if r["stopped"] else "to its end"))
        sys.stdout.flush()
    if total:
        print("\nover %d bins: %d of %d parts placed right (%.1f %%); %d runs stopped early%s" %
              (a.seeds - missing, right, total, 100.0 * right / total, stopped,
               "; %d without a result" % missing if missing else ""))
        where_not_right(range(a.first_seed, a.first_seed + a.seeds), a.out)
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Seeded runs of graphs/handover_tof_wam.yaml: handover success and the box's position error
(hand still / hand moving), per configuration, as markdown tables (docs/setups/handover.md).

  tools/handover_runs.py [--build build] [--seeds 20] [--frames 600] [--ablation [--ablation-seeds 5]]
                         [--only-ablation] [--set KEY=VALUE ...] [--out DIR]

Each run: `graspflow run graphs/handover_tof_wam.yaml --set seed=S --set path_jitter=0.05
--set path_start=12` (the hand carries the box for the last 8 s of its loop, then holds it
still; the seed moves the whole path by up to +-5 cm per axis), its report JSON kept under DIR.
--ablation adds the variants: the variance filter without its gap rule, no variance filter, no
occlusion cells, the paper's cell minimum, the similarity instead of the affine refinement, the
centre pixel's depth instead of the votes'. --set adds an override to every run (e.g.
--set to_lab.max_skew_ms=34 or --set realism=ideal). The summary gives per configuration the mean
servo loops to the grasp and the share of lab frames whose newest ToF cloud was too far away in
time (`tof_to_camera max_skew_ms`): no depth, no target that frame.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

CONFIGS = {
    "graspflow (filter 3 + gap rule, cells 10 near-median, affine, votes)": [],
    "filter without the gap rule (max_gap_ms 0)": ["max_gap_ms=0"],
    "no variance filter (filter_frames 1)": ["filter_frames=1"],
    "no occlusion cells (cell 1: z-buffer)": ["cell=1"],
    "paper's cell minimum (near_band 0)": ["near_band=0"],
    "similarity only (find.refine=similarity)": ["find.refine=similarity"],
    "centre pixel's depth (locate.depth_from=centre)": ["locate.depth_from=centre"],
}


def run(build, sets, frames, report):
    cmd = [os.path.join(build, "bin", "graspflow"), "run", os.path.join(HERE, "graphs", "handover_tof_wam.yaml"), "-q",
           "--frames", str(frames), "--report", report]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        return None, p.stdout.strip().splitlines()[-1] if p.stdout.strip() else "exit %d" % p.returncode
    with open(report) as f:
        return json.load(f)["metrics"], None


def mean(m, name):
    v = m.get(name)
    return v["mean"] if v and v.get("count", 0) > 0 else None


def stale_frames(m, report):
    """(lab frames without depth, lab frames) of one run: those whose cloud tof_to_camera refused
    as too old (sync `latest`), and those its `nearest` sync dropped for want of a ToF frame close
    enough in time (the lab camera's frames that tof_to_camera never saw)."""
    with open(report) as f:
        nodes = json.load(f).get("nodes", {})
    lab, to_lab = (nodes.get("lab") or {}).get("count", 0), (nodes.get("to_lab") or {}).get("count", 0)
    return (m.get("lab_stale_cloud") or {}).get("count", 0) + max(0, lab - to_lab), lab


def fmt(v, digits=1):
    return "-" if v is None else ("%.*f" % (digits, v))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(HERE, "build"))
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--frames", type=int, default=600)
    ap.add_argument("--ablation", action="store_true")
    ap.add_argument("--ablation-seeds", type=int, default=5)
    ap.add_argument("--only-ablation", action="store_true", help="the variants only (not the main configuration)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override for every run")
    ap.add_argument("--out", default="/tmp/graspflow_handover_runs")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    configs = CONFIGS if a.ablation or a.only_ablation else dict(list(CONFIGS.items())[:1])
    summary = []
    for ci, (name, extra) in enumerate(configs.items()):
        if ci == 0 and a.only_ablation:
            continue
        seeds = a.seeds if ci == 0 else a.ablation_seeds
        rows, taken, still, moving, errors, loops, stale, frames = [], 0, [], [], [], [], 0, 0
        for seed in range(1, seeds + 1):
            sets = ["seed=%d" % seed, "path_jitter=0.05", "path_start=12"] + extra + a.set
            m, err = run(a.build, sets, a.frames, os.path.join(a.out, "c%d_s%d.json" % (ci, seed)))
            if m is None:
                errors.append("seed %d: %s" % (seed, err))
                rows.append((seed, "error", None, None, None))
                continue
            ok = (m.get("grasp_success") or {}).get("max", 0) >= 1
            taken += ok
            s, mv = mean(m, "position_error_still_mm"), mean(m, "position_error_moving_mm")
            if s is not None:
                still.append(s)
            if mv is not None:
                moving.append(mv)
            rows.append((seed, "taken" if ok else "not taken", s, mv, (m.get("arm_motion_s") or {}).get("count")))
            if rows[-1][4] is not None:
                loops.append(rows[-1][4])
            k, n = stale_frames(m, os.path.join(a.out, "c%d_s%d.json" % (ci, seed)))
            stale, frames = stale + k, frames + n
            print("%s | seed %d: %s, still %s mm, moving %s mm" % (name, seed, rows[-1][1], fmt(s), fmt(mv)), file=sys.stderr)
        if ci == 0:
            print("\n| seed | handover | error, hand still (mean mm) | error, hand moving (mean mm) | arm loops |")
            print("|---|---|---|---|---|")
            for r in rows:
                print("| %d | %s | %s | %s | %s |" % (r[0], r[1], fmt(r[2]), fmt(r[3]), r[4] if r[4] is not None else "-"))
        summary.append((name, seeds, taken, sum(still) / len(still) if still else None,
                        sum(moving) / len(moving) if moving else None, sum(loops) / len(loops) if loops else None,
                        100.0 * stale / frames if frames else None, errors))
    print("\n| configuration | runs | taken | error, hand still (mean mm) | error, hand moving (mean mm) "
          "| arm loops (mean) | lab frames without depth |")
    print("|---|---|---|---|---|---|---|")
    for name, n, taken, s, mv, lp, st, errors in summary:
        print("| %s | %d | %d (%.0f%%) | %s | %s | %s | %s%% |" % (name, n, taken, 100.0 * taken / n, fmt(s), fmt(mv), fmt(lp),
                                                               fmt(st)))
        for e in errors:
            print("|  | error: %s | | | | | |" % e)


if __name__ == "__main__":
    main()

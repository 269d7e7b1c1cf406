#!/usr/bin/env python3
"""Spreads over seeds of `cairn run` scenarios: each scenario is run with --seed-offset
0..N-1 on the stepped clock (--speed max), and the figures of its reports are printed as
median [min, max] over the seeds; the second and later scenarios also as the median of
their per-seed ratio to the first one's (the same seed offsets, so the same noise streams
where the scenarios share robots).

  tests/experiments/scenario_seeds.py --seeds 20 thesis-office thesis-office-laser-mount
  tests/experiments/scenario_seeds.py --seeds 20 thesis-office "thesis-office --grid-reinsert"

Each positional argument is a scenario, optionally followed by more `cairn run` options in
the same (quoted) argument: a variant of it, compared seed by seed.

Options: --seeds N (default 10), --first K (the first seed offset, default 0), --duration S
(default: the scenario's), --real-time (runs in real time instead of on the stepped clock:
for comparing the two; mind the machine's load), --cairn PATH
(default build/bin/cairn), --jobs J (runs at once, default 1), --keep DIR (keep the reports).
A run that fails is reported and left out of the figures; the exit code is then 1.
"""
import argparse
import concurrent.futures
import json
import os
import shlex
import statistics
import subprocess
import sys
import tempfile


def figures(report):
    """The figures compared, by name, from one run's report."""
    out = {}
    for rid, robot in sorted(report["robots"].items(), key=lambda kv: int(kv[0])):
        if robot.get("ate_rmse") is not None:
            out[f"robot {rid} ATE [m]"] = robot["ate_rmse"]
        if robot.get("dead_reckoning_ate_rmse") is not None:  # what SLAM was fed (wheels or fused)
            out[f"robot {rid} motion ATE [m]"] = robot["dead_reckoning_ate_rmse"]
        counts = robot.get("motion_counters") or {}
        for key in ("compass_refused_gate", "compass_lockouts_ended"):
            if key in counts:
                out[f"robot {rid} {key.replace('_', ' ')}"] = counts[key]
    m = report["map"]
    if m.get("matched_lines"):  # a map without lines has no line error
        out["line RMSE [m]"] = m.get("line_rmse")
        out["angle RMSE [deg]"] = m.get("angle_rmse_deg")
        out["duplicate pairs"] = m.get("duplicates")
    out["missed walls"] = m.get("missed_walls")
    g = report.get("grid") or {}
    if g.get("seen_share") is not None:
        out["grid seen [%]"] = 100.0 * g["seen_share"]
        out["grid agreeing [%]"] = 100.0 * g["agreement"]
    lm = report.get("landmarks") or {}
    if lm.get("mapped"):
        out["landmark RMSE [m]"] = lm["rmse"]
    # Counts some reports give as the list of what they count.
    return {k: (len(v) if isinstance(v, list) else v) for k, v in out.items() if v is not None}


def run(cairn, variant, offset, duration, folder, real_time):
    words = shlex.split(variant)
    name = "-".join([os.path.splitext(os.path.basename(words[0]))[0]] + [w.strip("-") for w in words[1:]])
    report = os.path.join(folder, f"{name}-{offset}.json")
    args = [cairn, "run", "--scenario", words[0], "--seed-offset", str(offset), "--report", report,
            *([] if real_time else ["--speed", "max"]), "--db", os.path.join(folder, f"{name}-{offset}.db"), "--map-interval", "0", "--estimate-rate", "0"] + words[1:]
    if duration:
        args += ["--duration", str(duration)]
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        return None, f"{variant} seed offset {offset}: exit {done.returncode}: {done.stderr.strip().splitlines()[-1:]}"
    with open(report) as f:
        return figures(json.load(f)), None


def spread(values):
    return f"{statistics.median(values):.4g} [{min(values):.4g}, {max(values):.4g}]"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scenarios", nargs="+")
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--first", type=int, default=0)
    p.add_argument("--duration", type=float, default=0)
    p.add_argument("--real-time", action="store_true")
    p.add_argument("--cairn", default=os.path.join("build", "bin", "cairn"))
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--keep")
    a = p.parse_args()
    folder = a.keep or tempfile.mkdtemp(prefix="cairn-seeds.")
    os.makedirs(folder, exist_ok=True)
    results = {s: {} for s in a.scenarios}
    failed = False
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        offsets = range(a.first, a.first + a.seeds)
        jobs = {pool.submit(run, a.cairn, s, k, a.duration, folder, a.real_time): (s, k) for s in a.scenarios for k in offsets}
        for job in concurrent.futures.as_completed(jobs):
            s, k = jobs[job]
            fig, error = job.result()
            if error:
                print(error, file=sys.stderr)
                failed = True
            else:
                results[s][k] = fig
    first = a.scenarios[0]
    for s in a.scenarios:
        runs = results[s]
        print(f"\n{s}: {len(runs)} of {a.seeds} seeds (offsets {a.first}-{a.first + a.seeds - 1}"
              + (f", {a.duration:g} s each" if a.duration else "") + (", real time" if a.real_time else ", stepped clock") + ")")
        names = sorted({n for fig in runs.values() for n in fig}, key=lambda n: (not n.startswith("robot"), n))
        for n in names:
            values = [fig[n] for fig in runs.values() if n in fig]
            line = f"  {n:22s} {spread(values)}"
            if s != first:
                ratios = [runs[k][n] / results[first][k][n] for k in runs
                          if k in results[first] and n in runs[k] and n in results[first][k] and results[first][k][n]]
                if ratios:
                    line += f"   ratio to {first}: median {statistics.median(ratios):.3g}"
            print(line)
    print(f"\nreports in {folder}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

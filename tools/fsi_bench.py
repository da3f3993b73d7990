#!/usr/bin/env python3
"""./fsi bench [NAME...] [--repeats N] [--record]: runs bench/NAME/run.sh (all when no NAME)
N times (default 5), prints each figure as `name: median unit (min .. max over N)`, plus each
benchmark's wall-clock and CPU time per repeat, and the machine's load (/proc/loadavg) before
every repeat. With --record appends them to bench/RESULTS.md with the date, the machine, the
commit and the load; a block measured on a loaded machine says so.

Figures are what the benchmark programs print: wall-clock rates and times are the headline
ones, CPU-time figures carry `_cpu` in their name."""
import argparse
import datetime
import os
import platform
import re
import resource
import statistics
import subprocess
import sys
import time

FIGURE = re.compile(r"^([A-Za-z0-9_]+):\s+(\S+)\s*(.*)$")


def machine():
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{platform.node()}: {os.cpu_count()} cores, {cpu}"


def loadavg():
    """The 1, 5 and 15 minute load averages (None if /proc/loadavg is unreadable)."""
    try:
        with open("/proc/loadavg") as f:
            return tuple(float(x) for x in f.read().split()[:3])
    except (OSError, ValueError):
        return None


def loaded(load, cores):
    """A machine counts as loaded when, before a repeat, more than a quarter of its cores were
    busy on average over the last minute (the benchmark itself had not started yet)."""
    return load is not None and load[0] > 0.25 * cores


def as_number(text):
    try:
        return float(text)
    except ValueError:
        return None


def fmt(x):
    return f"{x:.4g}"


def run_once(script, env):
    """Runs one repeat; returns (figures {name: (value text, unit)} in order, wall s, cpu s,
    returncode, stderr)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    proc = subprocess.run(["bash", script], env=env, capture_output=True, text=True)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    figures = {}
    for line in proc.stdout.splitlines():
        m = FIGURE.match(line.strip())
        if m:
            figures[m.group(1)] = (m.group(2), m.group(3))
    return figures, wall, cpu, proc.returncode, proc.stderr


def summarise(name, repeats):
    """Rows (benchmark, figure, median, min, max, unit, n) from the repeats' figures; figures
    that are not numbers keep the last repeat's text."""
    order, values = [], {}
    for figs, _, _ in repeats:
        for k, (v, unit) in figs.items():
            if k not in values:
                order.append(k)
                values[k] = ([], unit, v)
            x = as_number(v)
            if x is not None:
                values[k][0].append(x)
            values[k] = (values[k][0], unit, v)
    rows = []
    for k in order:
        xs, unit, last = values[k]
        if xs:
            rows.append((name, k, fmt(statistics.median(xs)), fmt(min(xs)), fmt(max(xs)), unit, len(xs)))
        else:
            rows.append((name, k, last, "", "", unit, 1))
    walls = [w for _, w, _ in repeats]
    cpus = [c for _, _, c in repeats]
    rows.append((name, "wall_time_per_repeat", fmt(statistics.median(walls)), fmt(min(walls)), fmt(max(walls)),
                 "s", len(walls)))
    rows.append((name, "cpu_time_per_repeat", fmt(statistics.median(cpus)), fmt(min(cpus)), fmt(max(cpus)), "s",
                 len(cpus)))
    return rows


def main():
    ap = argparse.ArgumentParser(prog="./fsi bench")
    ap.add_argument("names", nargs="*")
    ap.add_argument("--root", required=True)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repeats", type=int, default=5, help="runs of each benchmark (median, min, max; >= 5 "
                                                           "for a recorded figure)")
    ap.add_argument("--record", action="store_true")
    args = ap.parse_args()
    if args.repeats < 1:
        sys.exit("fsi bench: --repeats must be >= 1")
    if args.record and args.repeats < 5:
        sys.exit("fsi bench: --record needs --repeats >= 5 (recorded figures are the median of at least 5 runs)")
    bench = os.path.join(args.root, "bench")
    available = sorted(d for d in os.listdir(bench) if os.path.exists(os.path.join(bench, d, "run.sh")))
    names = args.names or available
    for n in names:
        if n not in available:
            sys.exit(f"fsi bench: unknown benchmark '{n}' (available: {', '.join(available)})")
    env = dict(os.environ, FSI_BIN=os.path.abspath(args.bin), FSI_ROOT=os.path.abspath(args.root))
    cores = os.cpu_count() or 1
    rows, loads, failed = [], [], False
    for n in names:
        repeats = []
        for r in range(args.repeats):
            load = loadavg()
            loads.append(load)
            figs, wall, cpu, rc, err = run_once(os.path.join(bench, n, "run.sh"), env)
            print(f"# {n} repeat {r + 1}/{args.repeats}: {wall:.1f} s wall, {cpu:.1f} s CPU, "
                  f"load before {' '.join(map(str, load)) if load else '?'}", flush=True)
            if rc != 0:
                failed = True
                print(f"fsi bench: {n} failed (exit {rc}):\n{err[-2000:]}", file=sys.stderr)
                break
            repeats.append((figs, wall, cpu))
        if repeats:
            summary = summarise(n, repeats)
            for _, k, med, lo, hi, unit, cnt in summary:
                spread = f"  ({lo} .. {hi} over {cnt})" if lo else ""
                print(f"{k}: {med} {unit}{spread}", flush=True)
            rows += summary
    valid = [l for l in loads if l is not None]
    worst = max(valid, key=lambda l: l[0]) if valid else None
    is_loaded = any(loaded(l, cores) for l in valid)
    if worst:
        print(f"# load before the repeats: max 1-min {worst[0]} on {cores} cores"
              f"{' — LOADED: figures include other jobs' if is_loaded else ''}")
    if args.record and rows:
        commit = subprocess.run(["git", "-C", args.root, "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", args.root, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        load_text = "; ".join(" ".join(map(str, l)) for l in valid) or "unreadable"
        lines = [f"\n### {stamp} — `./fsi bench {' '.join(names)} --repeats {args.repeats}`\n",
                 f"Machine: {machine()}; commit {commit}{' (with local changes)' if dirty else ''}\n",
                 f"Load (/proc/loadavg 1/5/15 min, before each repeat): {load_text}\n",
                 ("**Measured on a loaded machine** (1-min load above a quarter of the cores before a "
                  "repeat): wall-clock figures include the other jobs; compare the `_cpu` figures.\n"
                  if is_loaded else "Machine idle before every repeat.\n"),
                 f"\nMedian of {args.repeats} repeats (min .. max); wall clock unless the name says `_cpu`.\n\n",
                 "| benchmark | figure | median | min | max | unit |\n|---|---|---|---|---|---|\n"]
        lines += [f"| {n} | `{k}` | {med} | {lo} | {hi} | {u} |\n" for n, k, med, lo, hi, u, _ in rows]
        with open(os.path.join(bench, "RESULTS.md"), "a") as f:
            f.writelines(lines)
        print(f"recorded {len(rows)} figures in bench/RESULTS.md")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

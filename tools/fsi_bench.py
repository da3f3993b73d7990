#!/usr/bin/env python3
"""./fsi bench [NAME...] [--record]: runs bench/NAME/run.sh (all when no NAME), prints each
figure as `name: value unit`, and with --record appends them to bench/RESULTS.md with the
date, the machine and the commit."""
import argparse
import datetime
import os
import platform
import re
import subprocess
import sys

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


def main():
    ap = argparse.ArgumentParser(prog="./fsi bench")
    ap.add_argument("names", nargs="*")
    ap.add_argument("--root", required=True)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--record", action="store_true")
    args = ap.parse_args()
    bench = os.path.join(args.root, "bench")
    available = sorted(d for d in os.listdir(bench) if os.path.exists(os.path.join(bench, d, "run.sh")))
    names = args.names or available
    for n in names:
        if n not in available:
            sys.exit(f"fsi bench: unknown benchmark '{n}' (available: {', '.join(available)})")
    env = dict(os.environ, FSI_BIN=os.path.abspath(args.bin), FSI_ROOT=os.path.abspath(args.root))
    figures, failed = [], False
    for n in names:
        proc = subprocess.run(["bash", os.path.join(bench, n, "run.sh")], env=env, capture_output=True, text=True)
        for line in proc.stdout.splitlines():
            m = FIGURE.match(line.strip())
            if m:
                print(line.strip(), flush=True)
                figures.append((n, m.group(1), m.group(2), m.group(3)))
        if proc.returncode != 0:
            failed = True
            print(f"fsi bench: {n} failed (exit {proc.returncode}):\n{proc.stderr[-2000:]}", file=sys.stderr)
    if args.record and figures:
        commit = subprocess.run(["git", "-C", args.root, "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", args.root, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        lines = [f"\n### {stamp} — `./fsi bench {' '.join(names)}`\n",
                 f"Machine: {machine()}; commit {commit}{' (with local changes)' if dirty else ''}\n\n",
                 "| benchmark | figure | value | unit |\n|---|---|---|---|\n"]
        lines += [f"| {n} | `{k}` | {v} | {u} |\n" for n, k, v, u in figures]
        with open(os.path.join(bench, "RESULTS.md"), "a") as f:
            f.writelines(lines)
        print(f"recorded {len(figures)} figures in bench/RESULTS.md")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

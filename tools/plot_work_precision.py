#!/usr/bin/env python3
"""Work-precision of the porous-channel scene: run time against the change in its outputs.

    python3 tools/plot_work_precision.py --reference default LABEL=RUN_DIR[@REF] ... [--png docs/img/work_precision.png]

Each RUN_DIR is a finished ./fsi run of the scene followed by tools/porous_plots.py RUN_DIR
(porous_summary.json). Per run: wall time (the coupler's window loop, the sum of history.csv's
wall_s; RUN_DIR/elapsed_s, when present, the whole ./fsi run including start-up), and the outputs
permeability_rigid, σ_f at 0.997 before and after fracture (σ/(ρ_f U_b²)), broken_bonds_last (a
count: it scales with the number of bonds, so across grids read mean_damage, the mean fraction of
a particle's bonds broken, at the end; both only for runs with a fracture phase).
Errors are relative to the --reference run, the most accurate variant (the permeability's to
--reference-k when given: a finer grid affordable only through the rigid phase); a run given as
LABEL=RUN_DIR@REF is compared with the run labelled REF instead, for every output (a variant of
another scene, e.g. another material, against that scene's own reference). Prints a Markdown table
and writes the plot (one panel per output: |relative error| against wall time)."""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import porous_common as pc  # noqa: E402

OUTPUTS = [("permeability_rigid", "k rigid (m²)"), ("sigma_before", "σ_f 0.997 before"),
           ("sigma_after", "σ_f 0.997 after"), ("broken_bonds_last", "broken bonds"),
           ("mean_damage_last", "mean damage")]


def run_row(label, run_dir):
    with open(os.path.join(run_dir, "porous_summary.json")) as f:
        s = json.load(f)
    h = pc.read_csv_columns(os.path.join(run_dir, "history.csv"))
    st = s.get("stress", {})
    row = {"label": label, "dir": run_dir, "windows": int(h["wall_s"].size), "loop_s": float(h["wall_s"].sum()),
           "permeability_rigid": s.get("permeability_rigid"),
           "sigma_before": st.get("before fracture", {}).get("sigma_f_0.997"),
           "sigma_after": st.get("after", {}).get("sigma_f_0.997"),
           "broken_bonds_last": s.get("broken_bonds_last")}
    sdir = pc.participant_dir(run_dir, pc.load_scene(run_dir), "fsi-solid")
    wm = os.path.join(sdir, "window_metrics.csv") if sdir else ""
    row["mean_damage_last"] = (float(pc.read_window_metrics(wm)["mean_damage"][-1])
                               if os.path.exists(wm) and row["sigma_after"] is not None else None)
    if "phase" in h and h["phase"].max() < 1:  # the rigid phase only: the solid never loaded
        row.update(sigma_before=None, sigma_after=None, broken_bonds_last=None, mean_damage_last=None)
    el = os.path.join(run_dir, "elapsed_s")
    row["elapsed_s"] = float(open(el).read().split()[0]) if os.path.exists(el) else None
    scene = pc.load_scene(run_dir)
    phases = sorted(set(int(v) for v in h["phase"])) if "phase" in h else []
    row["s_per_window"] = {str(p): float(h["wall_s"][h["phase"] == p].mean()) for p in phases}
    row["end_time"] = float(scene.get("run", {}).get("end_time", 0.0))
    return row


def rel_err(v, ref):
    if v is None or ref is None or ref == 0:
        return None
    return abs(v - ref) / abs(ref)


def fmt(v, f="{:.4g}"):
    return "—" if v is None else f.format(v)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", metavar="LABEL=RUN_DIR[@REF]")
    ap.add_argument("--reference", required=True, help="label of the most accurate run")
    ap.add_argument("--reference-k", default=None,
                    help="label of the most accurate run for permeability_rigid (default: --reference), e.g. a "
                         "finer grid run through the rigid phase only")
    ap.add_argument("--png", default=None)
    ap.add_argument("--json", default=None, help="write the rows as JSON")
    ap.add_argument("--title", default="", help="the plot's title (machine, load)")
    a = ap.parse_args(argv)
    rows, own_ref = [], {}
    for spec in a.runs:
        label, _, d = spec.partition("=")
        d, _, group_ref = d.partition("@")
        rows.append(run_row(label, d))
        if group_ref:
            own_ref[label] = group_ref
    ref = next((r for r in rows if r["label"] == a.reference), None)
    if ref is None:
        print(f"plot_work_precision: no run labelled '{a.reference}'", file=sys.stderr)
        return 1
    ref_k = next((r for r in rows if r["label"] == (a.reference_k or a.reference)), None)
    if ref_k is None:
        print(f"plot_work_precision: no run labelled '{a.reference_k}'", file=sys.stderr)
        return 1
    by_label = {r["label"]: r for r in rows}
    for label, g in own_ref.items():
        if g not in by_label:
            print(f"plot_work_precision: {label}@{g}: no run labelled '{g}'", file=sys.stderr)
            return 1
    for r in rows:
        g = by_label.get(own_ref.get(r["label"], ""))
        r["errors"] = {k: rel_err(r[k], g[k] if g else (ref_k if k == "permeability_rigid" else ref)[k])
                       for k, _ in OUTPUTS}
        r["reference"] = g["label"] if g else None
    head = ("| variant | windows | wall, loop (s) | wall, total (s) | " + " | ".join(n for _, n in OUTPUTS)
            + " | " + " | ".join(f"err {n}" for _, n in OUTPUTS) + " |")
    print(head)
    print("|" + "---|" * (4 + 2 * len(OUTPUTS)))
    for r in rows:
        print(f"| {r['label']} | {r['windows']} | {r['loop_s']:.1f} | {fmt(r['elapsed_s'], '{:.0f}')} | "
              + " | ".join(fmt(r[k]) for k, _ in OUTPUTS) + " | "
              + " | ".join(fmt(r["errors"][k], "{:.1%}") for k, _ in OUTPUTS) + " |")
    if a.json:
        with open(a.json + ".tmp", "w") as f:
            json.dump(rows, f, indent=1)
        os.replace(a.json + ".tmp", a.json)
    if a.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, len(OUTPUTS), figsize=(4 * len(OUTPUTS), 3.6))
        for ax, (k, name) in zip(axes, OUTPUTS):
            for i, r in enumerate(rows):
                e = r["errors"][k]
                if e is None:
                    continue
                y = max(e, 1e-4)  # the reference itself (0) drawn at the floor
                ax.loglog(r["loop_s"], y, "s" if r["reference"] else "o", color=f"C{i % 10}", label=r["label"])
                text = r["label"] + (f" (vs {r['reference']})" if r["reference"] else "")
                ax.annotate(text, (r["loop_s"], y), fontsize=7, xytext=(3, 3), textcoords="offset points")
            ax.set_title(name, fontsize=9)
            ax.set_xlabel("wall time of the window loop (s)")
            ax.grid(alpha=0.3, which="both")
        axes[0].set_ylabel(f"|relative error| vs {a.reference_k or a.reference} (floor 1e-4)")
        axes[1].set_ylabel(f"|relative error| vs {a.reference} (floor 1e-4)")
        if a.title:
            fig.suptitle(a.title, fontsize=10)
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(a.png)), exist_ok=True)
        tmp = a.png + ".tmp.png"
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, a.png)
        print(f"plot_work_precision: wrote {a.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

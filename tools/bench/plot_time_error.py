#!/usr/bin/python3
"""Draws the time/error plot of the volume-rendering benchmark: milliseconds per frame against
PSNR, one curve per method, from one or more CSV files; prints one JSON object.

    /usr/bin/python3 tools/bench/plot_time_error.py RESULTS.csv [MORE.csv ...] --out PLOT.png
        [--title "DVR, avm_angio, 512x512"] [--goal-db 40] [--goal-ms 16.7] [--annotate]
        [--rmse] [--psnr-ceiling-db 80]

Each CSV has the header `label,group,ms_per_frame,psnr_db,rmse`: group names a curve (e.g.
"raycast post", "raycast preintegrated", "slicing", "VTK GPU"), label the setting of the point
(e.g. "step 0.25 mm"). Rows of the same group from several files join one curve. The plot has
x = milliseconds per frame on a log axis, y = PSNR in dB; every group gets its own colour and
marker, its points joined in order of time; a dashed horizontal line marks --goal-db (default
40 dB) and, if given, a dotted vertical line --goal-ms. --annotate writes each point's label
beside it. PSNR that is infinite (identical images: "inf", or 999 and above as
tools/bench/image_error.py prints it) or above --psnr-ceiling-db is drawn at the ceiling with an
upward triangle and counted in the JSON. --rmse adds a second panel (RMSE in 8-bit units, log
axis, against the same time axis) to the right of the first; identical images (RMSE 0) are left
out of that panel. Rows with an empty or
non-numeric field are skipped and reported. Uses matplotlib's Agg backend (no display needed).
Prints {"out", "groups": {group: points}, "points", "clipped_psnr", "skipped_rows"}.
"""
import argparse
import csv
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

HEADER = ["label", "group", "ms_per_frame", "psnr_db", "rmse"]
MARKERS = ["o", "s", "D", "v", "P", "X", "*", "<", ">", "h", "p", "d"]  # "^" marks clipped PSNR
IDENTICAL_DB = 999.0


def parse_float(text):
    t = text.strip().lower()
    if t in ("inf", "+inf", "infinity"):
        return math.inf
    return float(t)


def log_ticks(axis):
    """1-2-5 ticks labelled as plain numbers, so a narrow log range still has labels."""
    axis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


def read_rows(paths):
    groups, skipped = {}, []
    for path in paths:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            fields = [h.strip() for h in (reader.fieldnames or [])]
            missing = [h for h in HEADER if h not in fields]
            if missing:
                raise SystemExit(f"plot_time_error: {path}: header lacks {', '.join(missing)} "
                                 f"(want {','.join(HEADER)})")
            for n, row in enumerate(reader, start=2):
                row = {k.strip(): (v or "") for k, v in row.items() if k is not None}
                try:
                    ms = parse_float(row["ms_per_frame"])
                    psnr = parse_float(row["psnr_db"])
                    rmse = parse_float(row["rmse"]) if row["rmse"].strip() else math.nan
                    if not (ms > 0 and math.isfinite(ms)):
                        raise ValueError("ms_per_frame must be a positive number")
                except (ValueError, KeyError) as e:
                    skipped.append(f"{path}:{n}: {e}")
                    continue
                group = row["group"].strip() or "(no group)"
                groups.setdefault(group, []).append({"label": row["label"].strip(), "ms": ms, "psnr_db": psnr,
                                                     "rmse": rmse, "file": path, "line": n})
    return groups, skipped


def main():
    p = argparse.ArgumentParser(description="time/error plot (ms per frame vs PSNR) from benchmark CSVs")
    p.add_argument("csv", nargs="+", help="CSV files with header label,group,ms_per_frame,psnr_db,rmse")
    p.add_argument("--out", required=True, help="output PNG")
    p.add_argument("--title", default="Time / error")
    p.add_argument("--goal-db", type=float, default=40.0, help="dashed horizontal goal line (dB), default 40")
    p.add_argument("--goal-ms", type=float, help="dotted vertical goal line (ms per frame)")
    p.add_argument("--annotate", action="store_true", help="write each point's label beside it")
    p.add_argument("--rmse", action="store_true", help="add an RMSE panel")
    p.add_argument("--psnr-ceiling-db", type=float, default=80.0,
                   help="PSNR above this (and infinite PSNR) is drawn at it, marked (default 80)")
    a = p.parse_args()

    groups, skipped = read_rows(a.csv)
    if not groups:
        print("plot_time_error: no usable rows in " + ", ".join(a.csv), file=sys.stderr)
        return 1
    ceiling = a.psnr_ceiling_db
    ncols = 2 if a.rmse else 1
    nlegend = len(groups) + 1 + (a.goal_ms is not None) + 1
    fig, axes = plt.subplots(1, ncols, figsize=(7.5 * ncols, 5.5 + 0.25 * math.ceil(nlegend / 3)), dpi=120,
                             squeeze=False)
    ax = axes[0][0]
    clipped = 0
    all_ms = []
    for n, (group, pts) in enumerate(groups.items()):
        pts.sort(key=lambda q: q["ms"])
        marker = MARKERS[n % len(MARKERS)]
        colour = f"C{n % 10}"
        xs = [q["ms"] for q in pts]
        all_ms += xs
        ys, capped = [], []
        for q in pts:
            over = q["psnr_db"] >= IDENTICAL_DB or q["psnr_db"] > ceiling or math.isinf(q["psnr_db"])
            ys.append(ceiling if over else q["psnr_db"])
            capped.append(over)
            clipped += int(over)
        ax.plot(xs, ys, "-", color=colour, marker=marker, markersize=7, linewidth=1.6, label=group)
        cx = [x for x, c in zip(xs, capped) if c]
        if cx:
            ax.plot(cx, [ceiling] * len(cx), linestyle="none", marker="^", markersize=12, markerfacecolor="none",
                    markeredgecolor=colour, markeredgewidth=1.5)
        if a.annotate:
            for x, y, q in zip(xs, ys, pts):
                ax.annotate(q["label"], (x, y), textcoords="offset points", xytext=(6, 5), fontsize=8, color=colour)
    ax.set_xscale("log")
    log_ticks(ax.xaxis)
    ax.set_xlabel("time per frame (ms, log scale)")
    ax.set_ylabel("PSNR against the reference (dB)")
    ax.axhline(a.goal_db, color="0.3", linestyle="--", linewidth=1.2, label=f"goal {a.goal_db:g} dB")
    if a.goal_ms is not None:
        ax.axvline(a.goal_ms, color="0.3", linestyle=":", linewidth=1.4, label=f"goal {a.goal_ms:g} ms")
    if clipped:
        ax.axhline(ceiling, color="0.75", linestyle="-", linewidth=0.8)
        ax.plot([], [], linestyle="none", marker="^", markersize=10, markerfacecolor="none", markeredgecolor="0.3",
                label=f"PSNR >= {ceiling:g} dB or identical (drawn at {ceiling:g})")
    ax.grid(True, which="major", alpha=0.4)
    ax.grid(True, which="minor", alpha=0.15)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, fontsize=9, frameon=False)
    ax.set_title(a.title)

    if a.rmse:
        bx = axes[0][1]
        for n, (group, pts) in enumerate(groups.items()):
            q2 = [q for q in pts if math.isfinite(q["rmse"]) and q["rmse"] > 0]
            if not q2:
                continue
            bx.plot([q["ms"] for q in q2], [q["rmse"] for q in q2], "-", color=f"C{n % 10}",
                    marker=MARKERS[n % len(MARKERS)], markersize=7, linewidth=1.6, label=group)
            if a.annotate:
                for q in q2:
                    bx.annotate(q["label"], (q["ms"], q["rmse"]), textcoords="offset points", xytext=(6, 5),
                                fontsize=8, color=f"C{n % 10}")
        bx.set_xscale("log")
        bx.set_yscale("log")
        log_ticks(bx.xaxis)
        log_ticks(bx.yaxis)
        bx.set_xlabel("time per frame (ms, log scale)")
        bx.set_ylabel("RMSE against the reference (8-bit units, log scale; 0 omitted)")
        goal_rmse = 255.0 / 10 ** (a.goal_db / 20.0)
        bx.axhline(goal_rmse, color="0.3", linestyle="--", linewidth=1.2,
                   label=f"goal {a.goal_db:g} dB = RMSE {goal_rmse:.2f}")
        if a.goal_ms is not None:
            bx.axvline(a.goal_ms, color="0.3", linestyle=":", linewidth=1.4, label=f"goal {a.goal_ms:g} ms")
        bx.grid(True, which="major", alpha=0.4)
        bx.grid(True, which="minor", alpha=0.15)
        bx.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, fontsize=9, frameon=False)
        bx.set_title(a.title + " (RMSE)")

    fig.tight_layout()
    fig.savefig(a.out)
    print(json.dumps({"out": a.out, "groups": {g: len(v) for g, v in groups.items()},
                      "points": sum(len(v) for v in groups.values()), "clipped_psnr": clipped,
                      "psnr_ceiling_db": ceiling, "skipped_rows": skipped}))
    return 0


if __name__ == "__main__":
    sys.exit(main())

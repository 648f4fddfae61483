#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Success-rate tables and plot of an envelope campaign (a `grid:` campaign file).

Usage: envelope_report.py CAMPAIGN_YAML OUT_DIR
  CAMPAIGN_YAML  the grid campaign the run used (hil_tests/bench/scenarios/envelope.yaml)
  OUT_DIR        the run's --out directory (reads summary.csv; writes envelope_success.png)
Prints markdown tables (docked / trials per pair of grid axes, marginalised over the others)
and the failures by cause. Grid cells are numbered as dock_bench expands them (campaign.cpp):
the last axis varies fastest. Only the `grid:` block's one-line lists are read (the format the
shipped campaign files use), so no YAML package is needed.
"""
import csv
import os
import re
import sys
from collections import Counter


def read_grid(path):
    axes = []
    in_grid = False
    for line in open(path, encoding="utf-8"):
        if re.match(r"^grid:\s*$", line):
            in_grid = True
            continue
        if in_grid:
            m = re.match(r"^\s+([\w.]+):\s*\[(.*)\]\s*$", line)
            if not m:
                if line.strip() and not line.startswith(" "):
                    break
                continue
            axes.append((m.group(1), [float(v) for v in m.group(2).split(",")]))
    if not axes:
        raise SystemExit(f"{path}: no one-line lists under 'grid:'")
    return axes


def cell_values(k, axes):
    vals = [None] * len(axes)
    for i in range(len(axes) - 1, -1, -1):
        m = len(axes[i][1])
        vals[i] = axes[i][1][k % m]
        k //= m
    return vals


def main(campaign, out):
    axes = read_grid(campaign)
    rows = list(csv.DictReader(open(os.path.join(out, "summary.csv"), encoding="utf-8")))
    total = 1
    for _, v in axes:
        total *= len(v)
    cells = []
    for r in rows:
        k = int(r["name"].rsplit("-", 1)[1]) % total
        cells.append((cell_values(k, axes), r["docked"] == "1", r["cause"]))
    docked = sum(d for _, d, _ in cells)
    print(f"docked {docked}/{len(cells)}\n")
    names = [a for a, _ in axes]
    for i in range(len(axes)):
        for j in range(i + 1, len(axes)):
            print(f"| {names[i]} \\ {names[j]} | " + " | ".join(f"{v:g}" for v in axes[j][1]) + " |")
            print("|---" * (len(axes[j][1]) + 1) + "|")
            for vi in axes[i][1]:
                line = []
                for vj in axes[j][1]:
                    sel = [d for v, d, _ in cells if v[i] == vi and v[j] == vj]
                    line.append(f"{sum(sel)}/{len(sel)}")
                print(f"| {vi:g} | " + " | ".join(line) + " |")
            print()
    causes = Counter(c for _, d, c in cells if not d)
    print("failures by cause: " + ", ".join(f"{c} x{n}" for c, n in causes.most_common()))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pairs = [(i, j) for i in range(len(axes)) for j in range(i + 1, len(axes))]
    fig, axs = plt.subplots(1, len(pairs), figsize=(4.2 * len(pairs), 3.6))
    if len(pairs) == 1:
        axs = [axs]
    for ax, (i, j) in zip(axs, pairs):
        grid = []
        for vi in axes[i][1]:
            row = []
            for vj in axes[j][1]:
                sel = [d for v, d, _ in cells if v[i] == vi and v[j] == vj]
                row.append(sum(sel) / len(sel) if sel else float("nan"))
            grid.append(row)
        im = ax.imshow(grid, vmin=0.0, vmax=1.0, cmap="RdYlGn", origin="lower", aspect="auto")
        ax.set_xticks(range(len(axes[j][1])), [f"{v:g}" for v in axes[j][1]])
        ax.set_yticks(range(len(axes[i][1])), [f"{v:g}" for v in axes[i][1]])
        ax.set_xlabel(names[j])
        ax.set_ylabel(names[i])
        for yi, row in enumerate(grid):
            for xi, v in enumerate(row):
                ax.text(xi, yi, f"{100 * v:.0f}", ha="center", va="center", fontsize=8)
    fig.colorbar(im, ax=axs[-1], label="docked fraction")
    fig.suptitle(f"envelope: docked {docked}/{len(cells)} (percent per cell)")
    fig.tight_layout()
    path = os.path.join(out, "envelope_success.png")
    fig.savefig(path, dpi=90)
    print(f"\nplot: {path}")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))

#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plots of a dock_bench campaign, like the seed paper's Figures 5-8.

Usage: /usr/bin/python3 plot.py OUT_DIR   (Debian's python3 with python3-matplotlib)
Reads OUT_DIR/summary.csv, OUT_DIR/samples.csv and OUT_DIR/trials/*.csv (if logged); writes
  fig5_tracks.png      top-down tracks of the follower and the bar (approach, per trial)
  fig6_distance.png    gate-to-bar distance over time, aligned on the end of the horizon
  fig7_tracking.png    histograms of the position and velocity tracking errors (approach)
  fig8_prediction.png  prediction error of D(T_f) over the approach, against time to T_f
  fig9_errors.png      errors at contact per axis (across / along / vertical) with the margins
"""
import csv
import math
import os
import sys
import zlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(out):
    summary = read_csv(os.path.join(out, "summary.csv"))
    samples = read_csv(os.path.join(out, "samples.csv")) if os.path.exists(
        os.path.join(out, "samples.csv")) else []
    names = [r["name"] for r in summary]
    docked = {r["name"]: r["docked"] == "1" for r in summary}
    logs = {}
    for n in names:
        p = os.path.join(out, "trials", n + ".csv")
        if os.path.exists(p) and os.path.getsize(p) > 0:
            logs[n] = read_csv(p)

    # Fig 5: top-down tracks (east right, north up) during the approach.
    if logs:
        shown = names[:min(len(names), 30)]
        cols = 6 if len(shown) > 12 else 4
        rows = max(1, math.ceil(len(shown) / cols))
        fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 3.0 * rows), squeeze=False)
        for ax in axes.flat:
            ax.set_visible(False)
        for ax, n in zip(axes.flat, shown):
            rows_ = [r for r in logs.get(n, []) if r["phase"] in ("approach", "captured", "ramp_down",
                                                                  "docked", "missed", "go_around")]
            if not rows_:
                continue
            ax.set_visible(True)
            ax.plot([float(r["gate_y"]) for r in rows_], [float(r["gate_x"]) for r in rows_],
                    "b-", lw=1, label="gate (follower)")
            ax.plot([float(r["bar_y"]) for r in rows_], [float(r["bar_x"]) for r in rows_],
                    "r-", lw=1.5, label="bar (leader)")
            ax.plot(float(rows_[0]["gate_y"]), float(rows_[0]["gate_x"]), "bo", ms=3)
            ax.set_title(n + (" (docked)" if docked.get(n) else " (not docked)"), fontsize=8)
            ax.set_aspect("equal", adjustable="datalim")
            ax.tick_params(labelsize=6)
        for ax in axes.flat:
            if ax.get_visible() and ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6)
                break
        fig.suptitle("Fig. 5 - top-down tracks during the approach (east right, north up, m)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig5_tracks.png"), dpi=90)
        plt.close(fig)

        # Fig 6: distance over time, aligned on the start of the approach.
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for n in names:
            rows_ = logs.get(n)
            if not rows_:
                continue
            t0 = next((float(r["t_s"]) for r in rows_ if r["phase"] == "approach"), None)
            if t0 is None:
                continue
            t = [float(r["t_s"]) - t0 for r in rows_]
            d = [float(r["dist_m"]) for r in rows_]
            ax.plot(t, d, "-", lw=0.8, color="g" if docked.get(n) else "r")
        ax.set_xlabel("time since the approach started (s)")
        ax.set_ylabel("gate capture point to bar (m)")
        ax.set_xlim(left=-5)
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_title("Fig. 6 - distance to the leader (green docked, red not)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig6_distance.png"), dpi=90)
        plt.close(fig)

    # Fig 7: tracking-error histograms.
    tp = [float(r["x"]) for r in samples if r["kind"] == "track"]
    tv = [float(r["y"]) for r in samples if r["kind"] == "track"]
    if tp:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
        a1.hist(tp, bins=50, color="steelblue")
        a1.axvline(0.05, color="k", ls="--", lw=1, label="0.05 m")
        a1.set_xlabel("position tracking error |p - p_ref| (m)")
        a1.legend()
        a2.hist(tv, bins=50, color="darkorange")
        a2.axvline(0.1, color="k", ls="--", lw=1, label="0.1 m/s")
        a2.set_xlabel("velocity tracking error |v - v_ref| (m/s)")
        a2.legend()
        s = sorted(tp)
        sv = sorted(tv)
        fig.suptitle("Fig. 7 - tracking errors over the approaches (p80 %.3f m, %.3f m/s)" %
                     (s[int(0.8 * (len(s) - 1))], sv[int(0.8 * (len(sv) - 1))]))
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig7_tracking.png"), dpi=90)
        plt.close(fig)

    # Fig 8: prediction error over time.
    pred = [r for r in samples if r["kind"] == "pred"]
    if pred:
        fig, ax = plt.subplots(figsize=(8, 4.5))
        by = {}
        for r in pred:
            by.setdefault(r["trial"], []).append((float(r["x"]), float(r["y"])))
        for n, pts in by.items():
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "-", lw=0.8,
                    color="g" if docked.get(n) else "r")
        ax.axhline(0.05, color="k", ls="--", lw=1)
        ax.set_xlabel("time to T_f (s)")
        ax.set_ylabel("|predicted D(T_f) - true bar(T_f)| (m)")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_title("Fig. 8 - prediction error of the intercept point during the approach")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig8_prediction.png"), dpi=90)
        plt.close(fig)

    # Fig 9: errors at contact per axis, with the capture margins.
    fig, ax = plt.subplots(figsize=(8, 4))
    for k, (col, m) in enumerate((("err_across_m", 0.0475), ("err_along_m", 0.2),
                                  ("err_vertical_m", None))):
        for r in summary:
            v = float(r[col])
            # Jitter from a CRC of the name, not hash(): str hashes change per process
            # (PYTHONHASHSEED), and two runs of one campaign must plot the same bytes.
            ax.plot(k + 0.1 * (zlib.crc32(r["name"].encode()) % 7 - 3) / 3.0, v, "o", ms=4,
                    color="g" if r["docked"] == "1" else "r")
        if m:
            ax.hlines([-m, m], k - 0.4, k + 0.4, colors="k", linestyles="--", lw=1)
    ax.set_xticks([0, 1, 2])
    ax.set_xticklabels(["across the bar", "along the bar", "vertical"])
    ax.set_ylabel("bar relative to the capture point at contact (m)")
    ax.grid(True, alpha=0.3)
    ax.set_title("Errors at contact (dashed: the gate's capture margins)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig9_errors.png"), dpi=90)
    plt.close(fig)
    print("plots written to", out)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))

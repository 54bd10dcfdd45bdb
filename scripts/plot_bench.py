#!/usr/bin/python3
"""Draws a viscache bench report as a PNG.

    scripts/plot_bench.py REPORT.json OUT.png

`bench scaling` reports: throughput, instant radiosity frame times and memory against the
triangle count (log x). `bench parameters` reports: agreement with exact rays, memory, build
time and snap accuracy against the record count, one line per map resolution.
Uses Debian's python3-matplotlib (scripts/install-deps.sh installs it).
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402

MIB = 1024.0 * 1024.0


def plot_scaling(report, fig):
    levels = sorted(report["levels"], key=lambda level: level["triangles"])
    tris = [level["triangles"] for level in levels]

    def column(key):
        return [level[key] for level in levels]

    ax = fig.add_subplot(1, 3, 1)
    ax.plot(tris, column("embree_mrays_s"), "o-", label="Embree closest hit")
    ax.plot(tris, column("cache_snap_mrays_s"), "s-", label="cache snap (checked)")
    if all("cache_snap_paper_mrays_s" in level for level in levels):
        ax.plot(tris, column("cache_snap_paper_mrays_s"), "^-", label="cache snap (paper)")
    ax.set_ylabel("MRays/s")
    ax.set_title("Path extension")

    ax = fig.add_subplot(1, 3, 2)
    for key, label in [("frame_ms_exact", "exact shadow rays"),
                       ("frame_ms_shadowmap", "shadow maps"),
                       ("frame_ms_cache", "cache"),
                       ("frame_ms_all_visible", "all visible (shading only)")]:
        ax.plot(tris, column(key), "o-", label=label)
    ax.set_yscale("log")
    ax.set_ylabel("ms per frame")
    ax.set_title("Instant radiosity frame")

    ax = fig.add_subplot(1, 3, 3)
    ax.plot(tris, [b / MIB for b in column("bvh_bytes")], "o-", label="Embree BVH")
    ax.plot(tris, [b / MIB for b in column("peak_rss_bytes")], "s-", label="process peak")
    ax.set_yscale("log")
    ax.set_ylabel("MiB")
    ax.set_title("Memory")

    for ax in fig.axes:
        ax.set_xscale("log")
        ax.set_xlabel("triangles")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small")


def plot_parameters(report, fig):
    runs = [run for run in report["runs"] if "skipped" not in run]
    resolutions = sorted({run["map_res"] for run in runs})
    panels = [
        ("agreement with exact rays", None),
        ("cache memory (MiB)", lambda run: run["bytes"] / MIB),
        ("build time (s)", lambda run: run["build_s"]),
        ("snaps within 5% of the exact hit", lambda run: run["snap_within_5_percent_of_exact"]),
    ]
    axes = [fig.add_subplot(2, 2, i + 1) for i in range(len(panels))]
    for res in resolutions:
        mine = sorted((run for run in runs if run["map_res"] == res), key=lambda r: r["records"])
        records = [run["records"] for run in mine]
        line, = axes[0].plot(records, [run["agreement_both_ends"] for run in mine], "o-",
                             label=f"{res}x{res}, both ends")
        axes[0].plot(records, [run["agreement_one_end"] for run in mine], "o--",
                     color=line.get_color(), label=f"{res}x{res}, one end")
        for ax, (_, value) in zip(axes[1:], panels[1:]):
            ax.plot(records, [value(run) for run in mine], "o-", label=f"{res}x{res}")
    every = sorted({run["records"] for run in runs})
    for ax, (title, _) in zip(axes, panels):
        ax.set_xscale("log", base=2)
        ax.set_xticks(every, [str(r) for r in every])
        ax.minorticks_off()
        ax.set_xlabel("records")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small")
    axes[1].set_yscale("log")
    axes[2].set_yscale("log")


PLOTTERS = {"scaling": (plot_scaling, (16, 4.8)), "parameters": (plot_parameters, (11, 8))}


def main(argv):
    if len(argv) != 3:
        sys.exit("usage: plot_bench.py REPORT.json OUT.png")
    path, out = argv[1], argv[2]
    try:
        with open(path) as f:
            report = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"plot_bench: {path}: {e}")
    kind = report.get("bench") if isinstance(report, dict) else None
    if kind not in PLOTTERS:
        sys.exit(f"plot_bench: {path}: a report of bench {kind!r}; this script draws "
                 f"{', '.join(sorted(PLOTTERS))}")
    plotter, size = PLOTTERS[kind]
    fig = plt.figure(figsize=size)
    try:
        plotter(report, fig)
    except (KeyError, TypeError) as e:
        sys.exit(f"plot_bench: {path}: not a complete bench {kind} report (missing {e})")
    scene = "/".join((report.get("scene") or "built-in Cornell box").split("/")[-2:])
    fig.suptitle(f"bench {kind}: {scene}")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv)

#!/usr/bin/env python3
"""Open-mesh benchmark: an MIT 6.837 scene whose open OBJ mesh has 16000 triangles against the
same scene with 1000, rendered by one or more csgrt binaries side by side.

    python3 tests/bench/run_mesh_bench.py --csgrt build/csgrt [--csgrt OTHER/csgrt ...]
                                          [--runs 5] [--threads 2]
                                          [--markdown tests/bench/RESULTS.md]

The scenes (tests/bench/scenes/open_mesh_N.txt and .obj, written by gen_scenes.py) are the
same height field over the same rectangle, seen by the same camera, under a sphere that shadows
it: an open mesh becomes one surface leaf per face, so the render phase measures what a ray pays
for the number of surfaces it could hit. The time compared is the render phase printed by
`csgrt render --stats` (primary and shadow rays; not load, compile or writing). Binaries and
scenes alternate run by run so all see the same machine load; the table shows medians. Target:
the 16000-triangle scene's render phase at most 2x the 1000-triangle one's.

With --markdown, the table replaces the file's section between the two MARKER lines below
(appended when there is none), so it lives beside run_render_bench.py's table.
"""
import argparse
import datetime
import os
import re
import statistics
import subprocess
import sys
import tempfile

from bench_common import replace_marked_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENES = ["open_mesh_1000", "open_mesh_16000"]
MARKER_BEGIN = "<!-- open-mesh benchmark (run_mesh_bench.py) -->"
MARKER_END = "<!-- end of open-mesh benchmark -->"


def cpu_name():
    try:
        out = subprocess.run(["lscpu"], stdout=subprocess.PIPE, text=True).stdout
        m = re.search(r"^Model name:\s*(.+)$", out, re.M)
        if m:
            return m.group(1).strip()
    except OSError:
        pass
    return "unknown CPU"


def render_phase(binary, scene, out, args):
    cmd = [binary, "render", scene, "-o", out, "--threads", str(args.threads),
           "--imgsize", "%d,%d" % (args.width, args.height), "--stats"]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.stderr.write(p.stdout + p.stderr)
        raise SystemExit("failed (%d): %s" % (p.returncode, " ".join(cmd)))
    m = re.search(r"render ([0-9.]+) s", p.stderr)
    if not m:
        raise SystemExit("no render phase in --stats of: " + " ".join(cmd))
    return float(m.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--csgrt", action="append", help="a csgrt binary (repeat to compare)")
    ap.add_argument("--label", action="append", help="a name for each --csgrt, in order")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--markdown", help="put the table into this file's open-mesh section")
    args = ap.parse_args()
    binaries = args.csgrt or [os.path.join(ROOT, "build", "csgrt")]
    labels = args.label or []
    labels += binaries[len(labels):]

    out_dir = tempfile.mkdtemp(prefix="csgrt-mesh-bench-")
    scene_dir = os.path.join(HERE, "scenes")
    started = datetime.datetime.now()
    times = {(b, s): [] for b in binaries for s in SCENES}
    for run in range(args.runs):
        for b_i, b in enumerate(binaries):
            for s in SCENES:
                out = os.path.join(out_dir, "%s.%d.png" % (s, b_i))
                t = render_phase(b, os.path.join(scene_dir, s + ".txt"), out, args)
                times[(b, s)].append(t)
                print("run %d  %-30s %-16s render %.3f s" % (run + 1, labels[b_i], s, t),
                      flush=True)

    rows = []
    for b_i, b in enumerate(binaries):
        lo = statistics.median(times[(b, SCENES[0])])
        hi = statistics.median(times[(b, SCENES[1])])
        ratio = hi / lo if lo > 0 else float("inf")
        rows.append("| %s | %.3f | %.3f | %.2fx | %s |" % (
            labels[b_i], lo, hi, ratio, "met" if ratio <= 2 else "NOT met"))
    table = ("| binary | 1000 triangles: render s | 16000 triangles: render s | 16k / 1k | "
             "target <= 2x |\n|---|---:|---:|---:|---|\n" + "\n".join(rows))
    print()
    print(table)

    if args.markdown:
        spread = "; ".join(
            "%s %s %.3f .. %.3f" % (labels[i], s.replace("open_mesh_", ""),
                                    min(times[(b, s)]), max(times[(b, s)]))
            for i, b in enumerate(binaries) for s in SCENES)
        section = (
            MARKER_BEGIN + "\n## Open mesh: 16000 against 1000 triangles (MIT 6.837 scene)\n\n"
            "Measured %s on %s, %d cores. `csgrt render --stats` render phase (primary and shadow "
            "rays), %dx%d, %d threads, median of %d runs, binaries and scenes alternating. The "
            "scenes (`open_mesh_1000.txt`, `open_mesh_16000.txt`) are one open height field over "
            "the same rectangle, 20x25 and 80x100 cells, same camera, light and shadowing "
            "sphere; every face is a lone surface leaf.\n\n%s\n\nSpread (min .. max s): %s.\n\n"
            "Reproduce: `python3 tests/bench/run_mesh_bench.py --csgrt build/csgrt --runs %d "
            "--threads %d --markdown tests/bench/RESULTS.md` (scenes: "
            "`python3 tests/bench/gen_scenes.py`).\n" % (
                started.strftime("%Y-%m-%d %H:%M"), cpu_name(), os.cpu_count() or 0,
                args.width, args.height, args.threads, args.runs, table, spread, args.runs,
                args.threads) + MARKER_END + "\n")
        replace_marked_section(args.markdown, MARKER_BEGIN, MARKER_END, section)
    return 0


if __name__ == "__main__":
    sys.exit(main())

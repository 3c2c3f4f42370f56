#!/usr/bin/env python3
"""Whole-render benchmark: the same scenes rendered by csgrt and by POV-Ray, side by side.

    python3 tests/bench/run_render_bench.py --csgrt build/csgrt [--runs 5] [--threads 2]
                                            [--markdown tests/bench/RESULTS.md]

Each scene (tests/bench/scenes/NAME.json and NAME.pov, written by gen_scenes.py) is rendered at
1920x1080 with one point light and shadows, no antialiasing, by `csgrt render --threads T` and by
`povray +WT<T> -A +Q9`, alternating the two renderers run by run so both see the same machine
load. Times are whole runs (start-up, parsing, rendering, writing the PNG: what a user waits
for), measured around the process; peak memory is the maximum resident set size reported by
/usr/bin/time -v (for csgrt, the sum of its renderer's and its image writer's peaks, from
--stats: the two processes run at the same time). The table shows medians over the runs; csgrt's Mrays/s is its render phase's
(primary + shadow rays) as printed by --stats.

The kernel columns compare the ray-tracing phases alone, from each renderer's own statistics in
the same runs: csgrt's render phase (`--stats`: "render S s") against POV-Ray's Trace Time (its
"Trace Time: ... (S seconds)" line). csgrt's wait for its image module (OpenImageIO's load, run
beside parsing and rendering) is shown beside the whole-run times: it differs by machine. The
kernel CPU columns compare the same phases in CPU seconds (csgrt's "render ... S s of CPU",
POV-Ray's "with S CPU-seconds total" under its Trace Time): on a machine with few cores the
image writer's load of OpenImageIO takes a core during csgrt's render phase (one render thread
waits for it), which the wall-clock kernel ratio counts against csgrt and the CPU ratio does not.
"""
import argparse
import datetime
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

from bench_common import machine, version

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENES = ["classic", "cube_minus_300_spheres", "cube_minus_3000_spheres", "menger_3",
          "union_10000_spheres"]
WIDTH, HEIGHT = 1920, 1080


def strip_comments(text):
    # // and /* */ outside strings (the scene files have no string containing them).
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def count_primitives(path):
    with open(path) as f:
        doc = json.loads(strip_comments(f.read()))
    ops = ("union", "intersection", "difference")

    def walk(n):
        for k in ops:
            if k in n:
                return sum(walk(c) for c in n[k])
        return 1

    return walk(doc["scene"])


def timed(cmd, env=None):
    """Runs cmd under /usr/bin/time -v; returns (wall seconds, peak RSS in MB, stderr text)."""
    full = ["/usr/bin/time", "-v"] + cmd
    t0 = time.perf_counter()
    p = subprocess.run(full, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.stderr.write(p.stdout + p.stderr)
        raise SystemExit("failed (%d): %s" % (p.returncode, " ".join(cmd)))
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr)
    rss = int(m.group(1)) / 1024.0 if m else float("nan")
    return wall, rss, p.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--csgrt", default=os.path.join(ROOT, "build", "csgrt"))
    ap.add_argument("--povray", default="povray")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--scenes", nargs="*", default=SCENES)
    ap.add_argument("--markdown", help="write the table (with date and machine) to this file")
    ap.add_argument("--keep", help="keep the rendered images in this folder")
    args = ap.parse_args()

    out_dir = args.keep or tempfile.mkdtemp(prefix="csgrt-bench-")
    os.makedirs(out_dir, exist_ok=True)
    scene_dir = os.path.join(HERE, "scenes")
    load_before = os.getloadavg()
    started = datetime.datetime.now()
    rows = []
    for name in args.scenes:
        js = os.path.join(scene_dir, name + ".json")
        pov = os.path.join(scene_dir, name + ".pov")
        prims = count_primitives(js)
        c_out = os.path.join(out_dir, name + ".csgrt.png")
        p_out = os.path.join(out_dir, name + ".povray.png")
        c_cmd = [args.csgrt, "render", js, "-o", c_out, "--threads", str(args.threads),
                 "--imgsize", "%d,%d" % (WIDTH, HEIGHT), "--samples", "1", "--stats"]
        p_cmd = [args.povray, "+I" + pov, "+O" + p_out, "+W%d" % WIDTH, "+H%d" % HEIGHT,
                 "+WT%d" % args.threads, "-A", "+Q9", "-D", "+FN"]
        c_times, c_rss, c_mrays, p_times, p_rss = [], [], [], [], []
        c_render, c_wait, p_trace = [], [], []
        c_render_cpu, p_trace_cpu = [], []
        for run in range(args.runs):
            wall, rss, err = timed(c_cmd)
            c_times.append(wall)
            # csgrt writes the image from a second process that runs beside the renderer;
            # /usr/bin/time reports the larger of the two, --stats their sum.
            both = re.search(r"memory\s+peak .*: ([0-9.]+) MB", err)
            c_rss.append(float(both.group(1)) if both else rss)
            m = re.search(r"rays\s+(\d+) primary, (\d+) shadow", err)
            r = re.search(r"render ([0-9.]+) s", err)
            if m and r and float(r.group(1)) > 0:
                c_mrays.append((int(m.group(1)) + int(m.group(2))) / float(r.group(1)) * 1e-6)
            if r:
                c_render.append(float(r.group(1)))
            rc = re.search(r"render [0-9.]+ s \([0-9.]+ Mrays/s; ([0-9.]+) s of CPU\)", err)
            if rc:
                c_render_cpu.append(float(rc.group(1)))
            w = re.search(r"\(([0-9.]+) s of it waiting for the image module\)", err)
            if w:
                c_wait.append(float(w.group(1)))
            wall, rss, p_err = timed(p_cmd)
            p_times.append(wall)
            p_rss.append(rss)
            t = re.search(r"Trace Time:.*\(([0-9.]+) seconds\)", p_err)
            if t:
                p_trace.append(float(t.group(1)))
            tc = re.search(r"Trace Time:.*\n.*with ([0-9.]+) CPU-seconds total", p_err)
            if tc:
                p_trace_cpu.append(float(tc.group(1)))
            sys.stderr.write("%-26s run %d/%d: csgrt %.3f s, POV-Ray %.3f s\n" %
                             (name, run + 1, args.runs, c_times[-1], p_times[-1]))
        c = statistics.median(c_times)
        p = statistics.median(p_times)
        nan = float("nan")
        kc = statistics.median(c_render) if c_render else nan
        kp = statistics.median(p_trace) if p_trace else nan
        kcc = statistics.median(c_render_cpu) if c_render_cpu else nan
        kpc = statistics.median(p_trace_cpu) if p_trace_cpu else nan
        rows.append(dict(scene=name, prims=prims, csgrt=c, povray=p, ratio=p / c,
                         k_csgrt=kc, k_povray=kp, k_ratio=kp / kc if kc > 0 else nan,
                         kc_csgrt=kcc, kc_povray=kpc, kc_ratio=kpc / kcc if kcc > 0 else nan,
                         wait=statistics.median(c_wait) if c_wait else nan,
                         mrays=statistics.median(c_mrays) if c_mrays else float("nan"),
                         c_rss=max(c_rss), p_rss=max(p_rss), c_min=min(c_times),
                         c_max=max(c_times), p_min=min(p_times), p_max=max(p_times)))
    load_after = os.getloadavg()

    lines = [
        "| scene | primitives | csgrt s | POV-Ray s | ratio | csgrt render s | POV-Ray trace s "
        "| kernel ratio | csgrt render CPU s | POV-Ray trace CPU s | kernel CPU ratio "
        "| image module wait s | csgrt Mrays/s | csgrt peak MB | POV-Ray peak MB |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append("| %s | %d | %.3f | %.3f | %.1fx | %.3f | %.3f | %.1fx | %.3f | %.3f | %.1fx "
                     "| %.3f | %.1f | %.0f | %.0f |" %
                     (r["scene"], r["prims"], r["csgrt"], r["povray"], r["ratio"], r["k_csgrt"],
                      r["k_povray"], r["k_ratio"], r["kc_csgrt"], r["kc_povray"], r["kc_ratio"],
                      r["wait"], r["mrays"], r["c_rss"], r["p_rss"]))
    table = "\n".join(lines)

    byname = {r["scene"]: r for r in rows}
    checks = []
    # The kernel targets (render phase against POV-Ray's trace time), then the whole runs.
    for scene, label, want in (("classic", "classic", 15),
                               ("cube_minus_300_spheres", "cube minus 300 spheres", 150),
                               ("menger_3", "menger level 3", 30),
                               ("union_10000_spheres", "union of 10000 spheres", 10)):
        if scene in byname:
            k = byname[scene]["k_ratio"]
            checks.append(("kernel: %s >= %dx POV-Ray's trace time" % (label, want), k >= want,
                           "%.1fx" % k))
    for scene, label, want in (("classic", "classic", 6),
                               ("cube_minus_300_spheres", "cube minus 300 spheres", 40)):
        if scene in byname:
            r = byname[scene]
            checks.append(("whole run: %s >= %dx faster than POV-Ray" % (label, want),
                           r["ratio"] >= want, "%.1fx, image module wait %.3f s" %
                           (r["ratio"], r["wait"])))
    if "cube_minus_300_spheres" in byname:
        r = byname["cube_minus_300_spheres"]
        if "cube_minus_3000_spheres" in byname:
            k = byname["cube_minus_3000_spheres"]["csgrt"] / r["csgrt"]
            checks.append(("cube minus 3000 spheres <= 2x the time of 300", k <= 2,
                           "%.2fx" % k))
    if rows:
        worst = max(r["c_rss"] for r in rows)
        checks.append(("csgrt peak memory < 200 MB on every scene", worst < 200,
                       "%.0f MB at most" % worst))
    check_lines = ["- %s: %s (%s)" % (what, "met" if ok else "NOT met", val)
                   for what, ok, val in checks]

    print(table)
    print()
    print("\n".join(check_lines))

    if args.markdown:
        spread = "\n".join(
            "| %s | %.3f .. %.3f | %.3f .. %.3f |" % (r["scene"], r["c_min"], r["c_max"],
                                                     r["p_min"], r["p_max"]) for r in rows)
        # Keep the section run_mesh_bench.py keeps in the same file.
        kept = ""
        if os.path.exists(args.markdown):
            with open(args.markdown) as f:
                old = f.read()
            # Every section after the table's is kept (each starts with an HTML comment).
            a = old.find("<!-- ")
            if a >= 0:
                kept = "\n" + old[a:]
        with open(args.markdown, "w") as f:
            f.write("# Whole-render benchmark: csgrt vs POV-Ray\n\n")
            f.write("Measured %s on %s.\n\n" % (started.strftime("%Y-%m-%d %H:%M"), machine()))
            f.write("%s; %s. %dx%d, one point light with shadows, one sample per pixel, "
                    "%d threads, median of %d runs each, the two renderers alternating. Load "
                    "average %.2f before, %.2f after.\n\n" %
                    (version([args.csgrt, "--version"]), version([args.povray, "--version"]),
                     WIDTH, HEIGHT, args.threads, args.runs, load_before[0], load_after[0]))
            f.write(table + "\n\n")
            f.write("Times are whole runs (start-up, parsing, rendering, writing the PNG), as a "
                    "user waits for them. Mrays/s is csgrt's render phase (primary + shadow "
                    "rays); the kernel ratio is POV-Ray's trace time over csgrt's render phase, "
                    "the kernel CPU ratio the same in CPU seconds (csgrt's renderer process "
                    "during its render phase; POV-Ray's CPU-seconds of its trace). "
                    "Peak memory is the maximum resident set size (/usr/bin/time -v; for csgrt the "
                    "sum of its two processes' peaks, renderer and image writer, from --stats)."
                    "\n\n")
            f.write("Targets:\n\n" + "\n".join(check_lines) + "\n\n")
            f.write("Spread (min .. max seconds):\n\n| scene | csgrt | POV-Ray |\n|---|---|---|\n"
                    + spread + "\n\n")
            scenes = "" if args.scenes == SCENES else " --scenes " + " ".join(args.scenes)
            f.write("Reproduce: `python3 tests/bench/run_render_bench.py --csgrt build/csgrt "
                    "--runs %d --threads %d%s --markdown tests/bench/RESULTS.md` (scenes: "
                    "`python3 tests/bench/gen_scenes.py`).\n" % (args.runs, args.threads, scenes))
            f.write(kept)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The OpenSCAD examples run: every example model rendered by csgrt in both facet modes.

    python3 tests/bench/run_openscad_examples.py --csgrt build/csgrt [--openscad]
                                                 [--examples /usr/share/openscad/examples]
                                                 [--slowest 8] [--timeout 600]
                                                 [--markdown tests/bench/RESULTS.md]

Each model (every .scad under --examples, the folder Debian's openscad package installs) is
rendered by `csgrt render MODEL -o OUT.png --imgsize 128 128` once with the default exact facets
and once with `--facets=openscad`, in a scratch folder. A run that exits 0 and writes the PNG
counts as rendered; one that exits otherwise (csgrt's refusal: status 2 and a located error) or
writes nothing counts as refused, with the line of its output that says why. Times are whole runs
(wall clock around the process, and the CPU seconds of the process and its children from
/usr/bin/time -v: what a user waits for, including openscad's own .csg export that csgrt runs).
With --openscad, openscad's own STL export of the same model (`openscad -o MODEL.stl MODEL`,
its geometry without a picture: its PNG export needs a display) is timed beside it.

The report lists the counts per mode, every refusal with its text, and the slowest runs. With
--markdown FILE the same goes into FILE as a section between this script's two HTML-comment
markers: an earlier section of this script's is replaced, the rest of the file is kept.
"""
import argparse
import datetime
import os
import re
import subprocess
import sys
import tempfile
import time

from bench_common import machine, replace_marked_section, version

MARKER_BEGIN = "<!-- OpenSCAD examples run (run_openscad_examples.py) -->"
MARKER_END = "<!-- end of OpenSCAD examples run -->"
MODES = ["exact", "openscad"]


def timed(cmd, cwd, timeout):
    """Runs cmd under /usr/bin/time -v; returns (exit status, wall s, CPU s, stderr text)."""
    full = ["/usr/bin/time", "-v"] + cmd
    t0 = time.perf_counter()
    try:
        p = subprocess.run(full, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, time.perf_counter() - t0, float("nan"), "timed out after %g s" % timeout
    wall = time.perf_counter() - t0
    user = re.search(r"User time \(seconds\): ([\d.]+)", p.stderr)
    system = re.search(r"System time \(seconds\): ([\d.]+)", p.stderr)
    cpu = float(user.group(1)) + float(system.group(1)) if user and system else float("nan")
    # time -v appends its report after the program's own stderr.
    text = p.stderr.split("\tCommand being timed:")[0]
    return p.returncode, wall, cpu, text


def refusal_text(text):
    """The line that says why: csgrt's located error, openscad's verdict on its top-level object
    (a 2-D or empty model has no STL), else a warning, else the last line."""
    lines = [l.strip() for l in text.splitlines() if l.strip()]
    for key in ("error", "top level object", "warning"):
        for l in lines:
            if key in l.lower():
                return l
    return lines[-1] if lines else "(no message)"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--csgrt", required=True, help="the csgrt binary to run")
    ap.add_argument("--examples", default="/usr/share/openscad/examples",
                    help="folder searched for .scad models (recursively)")
    ap.add_argument("--openscad", action="store_true",
                    help="also time openscad's own STL export of each model")
    ap.add_argument("--slowest", type=int, default=8, help="how many of the slowest runs to list")
    ap.add_argument("--timeout", type=float, default=600, help="seconds before a run is refused")
    ap.add_argument("--markdown", help="write the report as a section of this file")
    args = ap.parse_args()
    csgrt = os.path.abspath(args.csgrt)
    if not os.access(csgrt, os.X_OK):
        raise SystemExit("--csgrt %s: not an executable file" % args.csgrt)
    models = sorted(os.path.join(d, f) for d, _, files in os.walk(args.examples) for f in files
                    if f.endswith(".scad"))
    if not models:
        raise SystemExit("--examples %s: no .scad model found" % args.examples)

    started = datetime.datetime.now(datetime.timezone.utc)
    load_before = os.getloadavg()
    rows = []  # (model, mode, status, wall, cpu, text); mode "openscad STL" for openscad's own
    with tempfile.TemporaryDirectory(prefix="csgrt-examples-") as scratch:
        for n, model in enumerate(models):
            name = os.path.relpath(model, args.examples)
            out = os.path.join(scratch, "out.png")
            for mode in MODES:
                if os.path.exists(out):
                    os.remove(out)
                cmd = [csgrt, "render", model, "-o", out, "--imgsize", "128", "128"]
                if mode != "exact":
                    cmd.append("--facets=" + mode)
                status, wall, cpu, text = timed(cmd, scratch, args.timeout)
                ok = status == 0 and os.path.exists(out) and os.path.getsize(out) > 0
                rows.append((name, mode, ok, wall, cpu, "" if ok else refusal_text(text)))
            if args.openscad:
                # openscad resolves a relative -o against the model's folder: give it a full path.
                stl = os.path.join(scratch, "out.stl")
                status, wall, cpu, text = timed(["openscad", "-o", stl, model], scratch,
                                                args.timeout)
                ok = status == 0 and os.path.exists(stl)
                rows.append((name, "openscad STL", ok, wall, cpu, "" if ok else refusal_text(text)))
                if os.path.exists(stl):
                    os.remove(stl)
            sys.stderr.write("\r%d/%d %s" % (n + 1, len(models), " " * 40))
    sys.stderr.write("\n")
    load_after = os.getloadavg()

    lines = []
    lines.append("| run | models | rendered | refused | total wall s | total CPU s |")
    lines.append("|---|---|---|---|---|---|")
    for mode in MODES + (["openscad STL"] if args.openscad else []):
        rs = [r for r in rows if r[1] == mode]
        label = "openscad's STL export" if mode == "openscad STL" else "csgrt --facets=" + mode
        lines.append("| %s | %d | %d | %d | %.1f | %.1f |" %
                     (label, len(rs), sum(r[2] for r in rs), sum(not r[2] for r in rs),
                      sum(r[3] for r in rs), sum(r[4] for r in rs)))
    refused = [r for r in rows if not r[2]]
    lines.append("")
    if refused:
        lines.append("Refused:")
        lines.append("")
        for r in refused:
            lines.append("- %s (%s): %s" % (r[0], r[1], r[5]))
    else:
        lines.append("Refused: none.")
    lines.append("")
    ours = sorted((r for r in rows if r[1] in MODES), key=lambda r: -r[3])[:args.slowest]
    theirs = {r[0]: r for r in rows if r[1] == "openscad STL"}
    lines.append("Slowest csgrt runs (wall s, CPU s%s):" %
                 ("; openscad's STL export of the same model" if args.openscad else ""))
    lines.append("")
    if args.openscad:
        lines.append("| model | facets | wall s | CPU s | openscad wall s | openscad CPU s |")
        lines.append("|---|---|---|---|---|---|")
    else:
        lines.append("| model | facets | wall s | CPU s |")
        lines.append("|---|---|---|---|")
    for r in ours:
        row = "| %s | %s | %.2f | %.2f |" % (r[0], r[1], r[3], r[4])
        if args.openscad:
            o = theirs.get(r[0])
            row += " %.2f | %.2f |" % (o[3], o[4]) if o else " - | - |"
        lines.append(row)
    report = "\n".join(lines)
    print(report)

    if args.markdown:
        head = ("## OpenSCAD examples run\n\nMeasured %s on %s; %s; %s. Every .scad of `%s` "
                "rendered at 128x128 in both facet modes, one run each, whole runs timed. Load "
                "average %.2f before, %.2f after.\n\n" %
                (started.strftime("%Y-%m-%d %H:%M UTC"), machine(),
                 version([csgrt, "--version"]), version(["openscad", "--version"]),
                 args.examples, load_before[0], load_after[0]))
        repro = ("\nReproduce: `python3 tests/bench/run_openscad_examples.py --csgrt build/csgrt"
                 "%s --markdown FILE`.\n" % (" --openscad" if args.openscad else ""))
        section = MARKER_BEGIN + "\n" + head + report + "\n" + repro + MARKER_END + "\n"
        replace_marked_section(args.markdown, MARKER_BEGIN, MARKER_END, section)
    return 0


if __name__ == "__main__":
    sys.exit(main())

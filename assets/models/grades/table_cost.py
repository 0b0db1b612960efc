#!/usr/bin/env python3
"""What a table of each grade costs: captures every preset at two ray counts with the dome's
refinement threshold at the goal (capture.target_rel_error = TARGET, so facets split wherever
their children differ by more than it), reads each incidence's median relative facet error from
the report, and extrapolates along the measured slope to the rays and time at which the worst
incidence reaches TARGET.

    table_cost.py FOLIO_SIM [--rays 60000,240000] [--target 0.03] [--threads 2] [--grades a,b]

Prints a Markdown table: per grade and ray count the time (build, pilot), the facets, the range
of the incidences' median facet errors; then the slope (log error against log rays, between the
two counts, of the worst incidence) and the extrapolated rays per incidence and time to TARGET
(build + pilot + the main pass at the larger count's rate). An extrapolation, not a capture: while
the dome still refines, the slope is shallower than Monte Carlo's -1/2, and the extrapolation
holds only as far as the dome refines no further; a capture with capture.stop_when "median"
measures the real figure.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
GRADES = ["newsprint-45", "office-80", "matte-coated-60", "gloss-coated-115", "unbleached-bond-90"]


def option(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def capture(sim, model, rays, threads, workdir):
    report = os.path.join(workdir, "report.json")
    subprocess.run([sim, "run", model, "--rays", str(rays), "--threads", str(threads), "--quiet", "-o",
                    os.path.join(workdir, "table.gbrdf"), "--report", report], check=True)
    r = json.load(open(report))
    errors = [inc["facet_rel_stderr_median"] for inc in r["incidences"]]
    return {
        "rays": rays,
        "seconds": r["seconds"],
        "build": r["build_seconds"],
        "pilot": r["table"]["pilot_seconds"],
        "facets": r["table"]["reflection_leaves"],
        "incidences": len(errors),
        "worst": max(errors),
        "best": min(errors),
    }


def main():
    sim = sys.argv[1]
    counts = [int(x) for x in option("--rays", "60000,240000").split(",")]
    target = float(option("--target", "0.03"))
    threads = int(option("--threads", "2"))
    grades = option("--grades", ",".join(GRADES)).split(",")
    if len(counts) != 2 or counts[0] >= counts[1]:
        sys.exit("table_cost.py: --rays takes two counts, the smaller first")
    print("| grade | rays per incidence | time (build, pilot) | facets | median facet error (incidences) |")
    print("|---|---|---|---|---|")
    summary = []
    for g in grades:
        model = json.load(open(os.path.join(HERE, g + ".model.json")))
        model.setdefault("capture", {})["target_rel_error"] = target
        with tempfile.TemporaryDirectory() as work:
            path = os.path.join(work, g + ".model.json")
            json.dump(model, open(path, "w"))  # the presets name library materials only
            runs = [capture(sim, path, n, threads, work) for n in counts]
        for r in runs:
            print("| `%s` | %d | %.0f s (%.0f s, %.0f s) | %d | %.1f–%.1f %% |" %
                  (g, r["rays"], r["seconds"], r["build"], r["pilot"], r["facets"], 100 * r["best"],
                   100 * r["worst"]))
        a, b = runs
        slope = math.log(b["worst"] / a["worst"]) / math.log(b["rays"] / a["rays"])
        main_per_ray = (b["seconds"] - b["build"] - b["pilot"]) / (b["rays"] * b["incidences"])
        needed = b["rays"] * (b["worst"] / target) ** (-1 / slope) if slope < 0 else float("inf")
        hours = (b["build"] + b["pilot"] + main_per_ray * needed * b["incidences"]) / 3600
        summary.append((g, slope, needed, hours))
    print()
    print("| grade | slope | rays per incidence to %g %% (extrapolated) | time to it |" % (100 * target))
    print("|---|---|---|---|")
    for g, slope, needed, hours in summary:
        print("| `%s` | %.2f | %.2g | %.1f h |" % (g, slope, needed, hours))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Error against run time of capture.sampling "random" and "sobol" on the scenes in sampling/.

Each scene (one sample: the model's seed) is traced with --ray-seed 1..N at each ray count, by
each sampling. The spread of R over the N runs is the true error; the root mean square of the
reported standard errors is what the runs claimed; time is the mean wall-clock time of a run.
The variance ratio random / sobol at equal rays is given from the mean reported variances
(known to a few per cent: each run's error comes from many rays or batches) and from the spreads
(known to 1 / sqrt(2 (N - 1))); the cost per ray is the same, so it is the ratio of the times to
equal error (error falls as 1/sqrt(time) for both: batches are independent replicates).

  python3 tests/bench/sampling_study.py build/release/bin/folio-sim [--seeds 32] [--rays 4096,16384]
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def run(sim, model, ray_seed, rays, threads):
    out = subprocess.run([sim, "run", model, "--quiet", "--json", "--threads", str(threads), "--ray-seed",
                          str(ray_seed), "--rays", str(rays)], capture_output=True, text=True, check=True).stdout
    j = json.loads(out)
    inc = j["incidences"][0]
    return inc["reflectance"][0], inc["reflectance_stderr"][0], j["seconds"]


def with_sampling(path, sampling, tmp):
    j = json.load(open(path))
    j.setdefault("capture", {})["sampling"] = sampling
    out = os.path.join(tmp, f"{sampling}-{os.path.basename(path)}")
    json.dump(j, open(out, "w"))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sim")
    ap.add_argument("--seeds", type=int, default=32)
    ap.add_argument("--rays", default="4096,16384")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--scenes", default="stack-of-plates,sphere-pack,halftone,fibre-web")
    a = ap.parse_args()
    print("| scene | rays | sampling | R | spread | reported | spread / reported | s per run | variance ratio (reported, spread) |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for scene in a.scenes.split(","):
            path = os.path.join(HERE, "sampling", scene + ".model.json")
            for rays in [int(x) for x in a.rays.split(",")]:
                got = {}
                for sampling in ("random", "sobol"):
                    model = with_sampling(path, sampling, tmp)
                    runs = [run(a.sim, model, s + 1, rays, a.threads) for s in range(a.seeds)]
                    r = [x[0] for x in runs]
                    spread = statistics.stdev(r)
                    reported = math.sqrt(statistics.mean([x[1] ** 2 for x in runs]))
                    t = statistics.mean([x[2] for x in runs])
                    got[sampling] = (spread, reported)
                    gain = ""
                    if sampling == "sobol":
                        (sr, rr), (ss, rs) = got["random"], got["sobol"]
                        gain = f"{(rr / rs) ** 2:.2f}, {(sr / ss) ** 2:.2f}"
                    print(f"| {scene} | {rays} | {sampling} | {statistics.mean(r):.4f} | {spread:.5f} | {reported:.5f} | "
                          f"{spread / reported:.2f} | {t:.3f} | {gain} |", flush=True)
    # The spread of N runs is known to 1 / sqrt(2 (N - 1)) relative.
    print(f"\nspread known to +-{100 / math.sqrt(2 * (a.seeds - 1)):.0f} % (1 sigma) with {a.seeds} ray seeds")


if __name__ == "__main__":
    main()

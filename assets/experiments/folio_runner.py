"""Small helpers the experiment scripts share: run folio-sim on a model dict, ask the theory."""
import json
import os
import subprocess
import tempfile


def simulate(bin_dir, model, rays=None, seed=None, threads=None):
    """Runs `folio-sim run` on the model (a dict) and returns the report (a dict)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "model.json")
        report = os.path.join(tmp, "report.json")
        with open(path, "w") as f:
            json.dump(model, f)
        cmd = [os.path.join(bin_dir, "folio-sim"), "run", path, "--quiet", "--report", report]
        if rays:
            cmd += ["--rays", str(rays)]
        if seed is not None:
            cmd += ["--seed", str(seed)]
        if threads:
            cmd += ["--threads", str(threads)]
        subprocess.run(cmd, check=True)
        with open(report) as f:
            return json.load(f)


def theory_sb(bin_dir, **kw):
    """`folio-sim theory sb ... --json` with keyword arguments named like the flags."""
    cmd = [os.path.join(bin_dir, "folio-sim"), "theory", "sb", "--json"]
    for k, v in kw.items():
        cmd += ["--" + k.replace("_", "-"), str(v)]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def layers_model(count, theta=(0,), polarization="unpolarized", absorption=0.002, backing="none",
                 tile=100, rays=100000, seed=1):
    return {
        "name": f"layers-{count}",
        "light": {"wavelengths_nm": [670], "polarization": polarization},
        "incidence": {"theta_deg": list(theta), "phi_deg": [0]},
        "rays_per_incidence": rays,
        "seed": seed,
        "materials": {"cellulose": {"ior": 1.56, "absorption_per_um": absorption}},
        "sample": {"tile_um": [tile, tile], "backing": backing,
                   "components": [{"type": "layers", "count": count, "material": "cellulose",
                                   "thickness_um": 5, "gap_um": 5}]},
    }

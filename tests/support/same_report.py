# same_report.py A.json B.json: two folio-sim reports with the same R, T and rays per incidence
# on both sides (and the same incidences at their targets), and the same rays in all (exit 1 naming what differs).
import json
import sys

a, b = (json.load(open(p)) for p in sys.argv[1:3])
for side in ("incidences", "back_incidences"):
    assert len(a.get(side, [])) == len(b.get(side, [])), side
    for x, y in zip(a.get(side, []), b.get(side, [])):
        assert x["reflectance"] == y["reflectance"] and x["transmittance"] == y["transmittance"], side
        assert x["reflectance_stderr"] == y["reflectance_stderr"], side
        assert x["rays"] == y["rays"], side
        assert x.get("reached_target_rel_error") == y.get("reached_target_rel_error"), side
assert a["rays"] == b["rays"], (a["rays"], b["rays"])

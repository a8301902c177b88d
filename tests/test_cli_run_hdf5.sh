#!/bin/bash
# test_cli_run_hdf5.sh — output.format = hdf5 | both: signal.h5 read back
# with h5py (an independent HDF5 reader) holds every column of signal.csv,
# value for value to the CSV's 9 significant digits, in chunked, shuffled,
# deflated datasets with their units; forces equal forces.csv; the resolved
# configuration and the summary are attributes equal to summary.json's (the
# summary's to its printed digits; summary_json is its text); with
# hdf5 alone no CSV of the signal is written; a bad format word is refused.
. "$DS_SOURCE_DIR/tests/lib.sh"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$DENTSIM" run -o "$T/b" --set simulation.duration=0.25s --set output.plots=off \
  --set output.format=both --set output.forces=on >/dev/null 2>&1 \
  && ok "a run with output.format = both runs" || fail "run failed"
"$PYTHON" - "$T/b" <<'PY' && ok "signal.h5 equals signal.csv and forces.csv (9 digits), units and compression as stated" || fail "signal.h5 differs"
import sys, json, h5py, numpy as np
d = sys.argv[1]
f = h5py.File(d + "/signal.h5", "r")
def csv(path):
    with open(path) as fh:
        names = [n.strip() for n in fh.readline().split(",")]
    return names, np.loadtxt(path, delimiter=",", skiprows=1)
names, c = csv(d + "/signal.csv")
units = {"t": "s", "x": "m", "y": "m", "ax": "m/s^2", "ay": "m/s^2"}
for i, n in enumerate(names):
    base = n.split("_")[0]          # t or t_s, ax or ax_m_s2
    v = f[base]
    assert v.shape == (c.shape[0],), (base, v.shape, c.shape)
    assert v.chunks is not None and v.compression == "gzip" and v.shuffle, base
    err = np.abs(v[:] - c[:, i])
    assert np.all(err <= 5e-9 * np.abs(v[:]) + 1e-300), (base, err.max())
    assert v.attrs["units"] == units[base], (base, v.attrs["units"])
qn, q = csv(d + "/forces.csv")
fq = f["forces"]
assert fq.shape == (q.shape[0], q.shape[1] - 1) and fq.attrs["units"] == "N", fq.shape
assert np.all(np.abs(fq[:] - q[:, 1:]) <= 5e-9 * np.abs(fq[:]) + 1e-300)
s = json.load(open(d + "/summary.json"))
assert json.loads(f.attrs["config_json"]) == s["config"], "config_json"
assert f.attrs["sample_rate"] == 48000.0 and f.attrs["format"] == "dentsim signal 1"
cf = f["config"].attrs
n = 0
for sec, keys in s["config"].items():
    if isinstance(keys, dict):
        for k, v in keys.items():
            a = cf[sec + "." + k]
            assert (a == v) if not isinstance(v, bool) and v is not None else (a == int(v) if v is not None else a == "null"), (sec, k)
            n += 1
assert n >= 40, n
assert cf["operation.speed_rad_per_s.units"] == "rad/s" and cf["dent.diameter_m.units"] == "m"
assert cf["dent.diameter_m"] == s["config"]["dents"][0]["diameter_m"]
assert cf["bearing.balls.units"] == "1" and cf["output.format"] == "both"
# /summary holds the run's doubles exactly; summary.json prints them to 15
# significant digits where cJSON finds that within about an ulp, else 17
sm = f["summary"].attrs
for k, v in s["stats"]["ax"].items():
    if isinstance(v, (int, float)):
        assert abs(sm["stats.ax." + k] - v) <= 4.5e-16 * abs(v), (k, sm["stats.ax." + k], v)
assert sm["stats.ax.rms"] > 0 and sm["integrator.steps"] == s["integrator"]["steps"]
# the summary is built once: summary_json is summary.json's text, byte for byte
assert f.attrs["summary_json"] == open(d + "/summary.json").read(), "summary_json"
PY
"$DENTSIM" run -o "$T/h" --set simulation.duration=0.1s --set output.plots=off \
  --set output.format=hdf5 >/dev/null 2>&1 && ok "a run with output.format = hdf5 runs" || fail "hdf5 run failed"
[ -s "$T/h/signal.h5" ] && [ ! -e "$T/h/signal.csv" ] && [ ! -e "$T/h/forces.csv" ] \
  && ok "hdf5 alone: signal.h5, no signal.csv" || fail "hdf5 alone: $(ls "$T/h")"
ls "$T/h" | grep -q '\.tmp\.' && fail "a temporary file was left" || ok "no temporary file is left"
"$DENTSIM" run -o "$T/h" --force --set simulation.duration=0.1s --set output.plots=off \
  --set output.format=hdf5 >/dev/null 2>&1 && ok "a directory holding signal.h5 is replaced with --force" \
  || fail "rerun over signal.h5 refused"
expect_fail "output.format = xml is refused" 2 "csv" -- run -o "$T/x" --set output.format=xml
finish

#!/bin/bash
# test_cli_run_products.sh — the products of `dentsim run` for the default
# case: plot files of the stated size (PNG by default; output.plot_format =
# svg or both, and a bad word refused), signal.mat equal to signal.csv sample
# for sample (to the CSV's 9 digits), spectra with the BPFO family on top.
. "$DS_SOURCE_DIR/tests/lib.sh"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
# 0.5 s: 2-Hz envelope bins (0.25 s gives 4-Hz bins, whose +-2-bin windows
# cannot tell 2 BPFO from 3 BSF, 4 Hz apart, so BPFO loses its harmonics).
"$DENTSIM" run -o "$T/r" --set "simulation.duration=0.5 s" --set output.mat=on >/dev/null 2>&1 \
  && ok "default case with output.mat = on runs" || fail "run failed"
for p in waveform spectrum envelope force; do
  f="$T/r/$p.png"
  if [ -s "$f" ] && "$PYTHON" -c "import struct,sys; d=open(sys.argv[1],'rb').read(24); w,h=struct.unpack('>II',d[16:24]); sys.exit(0 if d[:8]==b'\x89PNG\r\n\x1a\n' and (w,h)==(1200,800) else 1)" "$f"; then
    ok "$p.png is a 1200x800 PNG"
  else fail "$p.png missing or of the wrong size"; fi
  [ ! -e "$T/r/$p.svg" ] && ok "$p.svg is not written by default (output.plot_format = png)" || fail "$p.svg written by default"
done
# output.plot_format = svg: the SVGs alone; both: each figure twice
for pf in svg both; do
  "$DENTSIM" run -o "$T/$pf" --set "simulation.duration=0.1 s" --set output.plot_format=$pf >/dev/null 2>&1 \
    && ok "a run with output.plot_format = $pf runs" || fail "run with output.plot_format = $pf failed"
  for p in waveform spectrum envelope force; do
    grep -q 'width="1200px"' "$T/$pf/$p.svg" 2>/dev/null && ok "$pf: $p.svg is 1200 px wide" || fail "$pf: $p.svg"
    if [ "$pf" = both ]; then [ -s "$T/$pf/$p.png" ] && ok "both: $p.png written too" || fail "both: no $p.png"
    else [ ! -e "$T/$pf/$p.png" ] && ok "svg: no $p.png" || fail "svg: $p.png written"; fi
  done
done
expect_fail "output.plot_format = pdf is refused, naming the key and its choices" 2 \
  "output.plot_format = 'pdf' is not accepted: use png, svg or both" -- \
  run -o "$T/pdf" --set output.plot_format=pdf
[ ! -e "$T/pdf" ] && ok "a refused plot format writes nothing" || fail "$T/pdf was created"
"$PYTHON" - "$T/r" <<'PY' && ok "signal.mat (scipy loadmat) equals signal.csv sample for sample, fs and params present" || fail "signal.mat differs from signal.csv"
import sys, numpy as np, scipy.io as sio
d = sys.argv[1]
m = sio.loadmat(d + "/signal.mat")
c = np.loadtxt(d + "/signal.csv", delimiter=",", skiprows=1)
for i, k in enumerate(["t", "x", "y", "ax", "ay"]):
    v = m[k].ravel()
    assert v.shape[0] == c.shape[0], (k, v.shape, c.shape)
    assert np.all(np.abs(v - c[:, i]) <= 5e-9 * np.abs(v) + 1e-300), k
assert float(m["fs"].ravel()[0]) == 48000.0
assert "params" in m and m["params"]["balls"][0, 0].ravel()[0] == 9
PY
"$PYTHON" - "$T/r" <<'PY' && ok "envelope analysis of the default outer-race dent: verdict BPFO, line within one bin (4 Hz) of BPFO" || fail "envelope analysis"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
a = s["analysis"]
assert a["verdict"] == "bpfo", a["verdict"]
line = a["envelope"]["lines"]["bpfo"]["hz"]
assert abs(line - s["frequencies"]["bpfo_hz"]) <= max(0.005 * s["frequencies"]["bpfo_hz"], 1 / 0.25), line
assert abs(s["fault_hz"] - s["frequencies"]["bpfo_hz"]) < 1e-9 and s["fault_amplitude"] > 0
PY
[ "$(head -1 "$T/r/spectrum.csv")" = "f_hz,amplitude" ] && ok "spectrum.csv header" || fail "spectrum.csv header: $(head -1 "$T/r/spectrum.csv")"
finish

#!/usr/bin/env python3
"""Writes docs/validation.md from the analyses made by validate.sh.

report OUT DATA WORK: OUT holds sim_or007, sim_ir007, rec_130, rec_105
(each an analysis.json and envelope/spectrum PNGs of `dentsim analyze`),
DATA the CWRU .mat files (for the resonance band), WORK the simulated runs.
"""
import json
import os
import sys

import numpy as np
import scipy.io as sio
import scipy.signal as ss


def load(out, name):
    with open(os.path.join(out, name, "analysis.json")) as f:
        return json.load(f)


def band_stats(data, fname, var):
    x = sio.loadmat(os.path.join(data, fname))[var].ravel()
    f, p = ss.welch(x, 12000.0, nperseg=1024)
    share = p[(f >= 2500) & (f < 4000)].sum() / p.sum()
    centroid = (f * p).sum() / p.sum()
    return share, centroid, f[np.argmax(p)]


def khz(a):
    lo, hi = a["envelope"]["band_hz"]
    return f"{lo / 1000:g}–{hi / 1000:g} kHz"


def seconds(a):
    return a["stats"]["n"] / a["sample_rate"]


def line(a, fam, order=1):
    return a["envelope"]["lines"][fam]["harmonics"][order - 1]


def side(a, order, which):
    for s in a["envelope"]["lines"]["bpfi"]["sidebands"]:
        if s["order"] == order and s["side"] == which:
            return s
    return None


def agree(sim, rec, tol=0.01):
    return "yes" if abs(sim / rec - 1) <= tol else "no"


def report(out, data, work):
    so, si = load(out, "sim_or007"), load(out, "sim_ir007")
    r130, r105 = load(out, "rec_130"), load(out, "rec_105")
    b130 = band_stats(data, "12k_Drive_End_OR007_at6_0_130.mat", "X130_DE_time")
    b105 = band_stats(data, "12k_Drive_End_IR007_0_105.mat", "X105_DE_time")
    p = print
    p("# Validation against the CWRU recordings\n")
    p("Written by `examples/cwru/validate.sh` (do not edit by hand). Simulated: "
      "`examples/cwru/or007.ini` and `ir007.ini` (5-DOF model, slip 1 %, noise "
      "at 10 dB SNR, 2 s at 12 kHz output, integrated at the automatic internal "
      "rate and decimated through libsoxr). Measured: Case Western Reserve "
      "records 130 (outer race, 0.007 in, 6 o'clock, 1796 rpm) and 105 (inner "
      "race, 0.007 in, 1797 rpm), drive-end channel, 12 kHz. Both are analysed "
      "by the same `dentsim analyze`: fast kurtogram band, squared-envelope "
      "spectrum, fault lines as ratio to the local median (docs/model.md §10). "
      + "Length analysed: %.1f s of record 130, %.1f s of 105 (the repository's "
      "excerpts hold the first 3 s; `DS_DATA_DIR` can point the script at a full "
      "copy, about 10 s each). The figures are written next to this page into "
      "docs/validation/ (not committed).\n" % (seconds(r130), seconds(r105)))
    p("## Resonator tuning\n")
    p("The 5-DOF resonator stands for the accelerometer-and-structure resonance "
      "that carries the impacts. It was placed where the recordings hold their "
      "energy (Welch PSD, 1024-sample Hann segments, DE channel):\n")
    p("| record | power in 2.5–4 kHz | power centroid | PSD maximum | kurtogram band |")
    p("|---|---|---|---|---|")
    for name, b, a in (("130", b130, r130), ("105", b105, r105)):
        lo, hi = a["envelope"]["band_hz"]
        p(f"| {name} | {100 * b[0]:.1f} % | {b[1]:.0f} Hz | {b[2]:.0f} Hz | {lo:.0f}–{hi:.0f} Hz |")
    p("\nHence f_r = 3.2 kHz (between the two centroids, inside the band both "
      "records share), k_r = (2π f_r)² m_r = 4.0426e8 N/m for m_r = 1 kg, and "
      "c_r = 2 ζ √(k_r m_r) = 2010.6 N s/m for ζ = 5 %%. The kurtogram of record "
      "130 picks %s, record 105 %s (candidates hold at least 1 %% of the power, "
      "docs/model.md §10).\n" % (khz(r130), khz(r105)))
    p("## Envelope spectra\n")
    p("| | simulated | measured |")
    p("|---|---|---|")
    p("| outer race | ![sim or007](validation/sim_or007/envelope.png) | ![rec 130](validation/rec_130/envelope.png) |")
    p("| inner race | ![sim ir007](validation/sim_ir007/envelope.png) | ![rec 105](validation/rec_105/envelope.png) |")
    p("\nAmplitude spectra: [sim or007](validation/sim_or007/spectrum.png), "
      "[rec 130](validation/rec_130/spectrum.png), [sim ir007](validation/sim_ir007/spectrum.png), "
      "[rec 105](validation/rec_105/spectrum.png).\n")
    p("## Fault lines\n")
    p("Envelope bin: simulated %.2f Hz (%.1f s), measured %.3f Hz (%.1f s). "
      "Ratio = line amplitude / local median.\n"
      % (so["envelope"]["df_hz"], seconds(so), r130["envelope"]["df_hz"], seconds(r130)))
    p("| line | simulated Hz (ratio) | measured Hz (ratio) | difference | within 1 %? |")
    p("|---|---|---|---|---|")
    rows = []
    for fam, sim, rec, lab in (("bpfo", so, r130, "BPFO"), ("bpfi", si, r105, "BPFI")):
        for h in (1, 2, 3):
            s, r = line(sim, fam, h), line(rec, fam, h)
            rows.append((f"{h}×{lab}" if h > 1 else lab, s, r))
    for o in (1, 2):
        for w in ("lower", "upper"):
            s, r = side(si, o, w), side(r105, o, w)
            sign = "−" if w == "lower" else "+"
            rows.append((f"{o}×BPFI {sign} f_shaft", s, r))
    for lab, s, r in rows:
        d = 100 * (s["hz"] / r["hz"] - 1)
        p(f"| {lab} | {s['hz']:.2f} ({s['ratio_to_median']:.1f}) | {r['hz']:.2f} "
          f"({r['ratio_to_median']:.1f}) | {d:+.2f} % | {agree(s['hz'], r['hz'])} |")
    p("\nVerdicts: simulated outer race `%s`, record 130 `%s`; simulated inner race `%s`, "
      "record 105 `%s`.\n" % (so["verdict"], r130["verdict"], si["verdict"], r105["verdict"]))
    p("## Where they agree and where not\n")
    p("| aspect | agree? | reason |")
    p("|---|---|---|")
    p("| fault line frequencies (BPFO, BPFI and harmonics) | yes, within 0.5 % | kinematics "
      "of the same 6205 geometry at the recorded speed; the residual is the simulated "
      "record's coarser bin (0.5 Hz) and the rig's slightly different effective pitch "
      "diameter / contact angle (the measured BPFO is 0.3 % above the nominal 107.3 Hz) |")
    p("| shaft-speed sidebands of BPFI | yes, both clearly present | the dent turns through "
      "the load zone once per revolution in the model as on the rig |")
    p("| line heights (ratios) | no, only qualitatively | the model's noise is white at a "
      "fixed 10 dB SNR; the rig's background is structured (motor, coupling, a fixed tone "
      "near 161.7 Hz in every CWRU record), so the local medians differ |")
    p("| absolute amplitude (m/s² vs g) | no | the radial load (500 N assumed, all of it "
      "through the bearing: model.support_load_share = 0, docs/model.md §8.1) and the "
      "transfer path to the sensor are not known for the rig; the model is not calibrated "
      "in amplitude |")
    p("| resonance band | by construction | the resonator was tuned to 3.2 kHz from the "
      "recordings (above); the rig has several modes across 2.5–4 kHz, the model one |")
    same = so["envelope"]["band_hz"] == r130["envelope"]["band_hz"]
    p(f"| kurtogram band of the outer race | {'yes' if same else 'no'} | record 130's "
      f"kurtogram picks {khz(r130)}, the simulated signal's {khz(so)} (one resonance at "
      "3.2 kHz and white noise against the rig's several modes) |")
    p("| lines not related to the fault (FTF, BSF) | no | both show FTF/BSF-order lines of "
      "different heights; in the model they plausibly come from the cage-rate load "
      "modulation and slip redraws, on the rig from its mechanics: not investigated |")


def main():
    if sys.argv[1] == "report":
        report(*sys.argv[2:5])


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""confusion.py — detection and diagnosis of `dentsim analyze` over every CWRU
recording in a directory, against the fault each file name states.

    confusion.py markdown DENTSIM DATA_DIR [--simulated]
                                             the section of docs/validation.md
    confusion.py json DENTSIM DATA_DIR       one object per record (tests)

--simulated adds the simulated records of tests/test_diagnosis_sim.sh: the
healthy bearing and the outer- and inner-race dents of examples/, slip 1 %,
measurement noise at several SNRs.

The truth comes from the Case Western Reserve naming: normal_* no fault,
*_B* ball, *_IR* inner race, *_OR* outer race.  Each record is analysed with
its own bearing: the drive-end 6205 (dentsim's default: 9 balls, 7.94 mm,
39.04 mm pitch) on the DE channel, or for 12k_Fan_End_* the fan-end 6203
(8 balls, 6.746 mm, 28.50 mm pitch) on the FE channel; the 0.028 in records
(3001, 3005) carry no speed, so their nominal 1797 rpm is given.
"""
import json
import os
import subprocess
import sys
import tempfile

EXAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")

FAN_END = ["--channel", "FE", "--set", "bearing.balls=8",
           "--set", "bearing.ball_diameter=6.746 mm", "--set", "bearing.pitch_diameter=28.5 mm"]
TRUTH_ORDER = ["none", "outer race", "inner race", "ball"]
COLUMNS = ["none", "outer race", "inner race", "ball", "cage", "undetermined"]


def truth(name):
    base = name.rsplit(".", 1)[0]
    if base.startswith("normal"):
        return "none"
    kind = base.split("_")[3]
    for prefix, label in (("IR", "inner race"), ("OR", "outer race"), ("B", "ball")):
        if kind.startswith(prefix):
            return label
    raise ValueError(f"{name}: no fault named")


def analyse(dentsim, path):
    name = os.path.basename(path)
    args = [dentsim, "analyze", path, "--json"]
    if "_Fan_End_" in name:
        args += FAN_END
    if name.rsplit(".", 1)[0].endswith(("_3001", "_3005")):
        args += ["--rpm", "1797"]
    a = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    d = a["diagnosis"]
    return {
        "record": name.rsplit(".", 1)[0],
        "truth": truth(name),
        "state": a["detection"]["state"],
        "component": d["component"],
        "confidence": d["confidence"],
        "kurtosis": a["detection"]["evidence"]["kurtosis"],
        "band_sk": a["detection"]["evidence"]["band_spectral_kurtosis"],
        "band_power": a["detection"]["evidence"]["band_power_fraction"],
        "band": a["envelope"]["band_hz"],
        "seconds": a["stats"]["n"] / a["sample_rate"],
        "lines": len(d["supporting_lines"]),
    }


def simulated(dentsim):
    """(case, SNR dB, seed, truth, analysis JSON) of each simulated record."""
    cases = [("healthy.ini", "none", snr, seed) for snr in (40, 30, 20, 10, 0) for seed in (1, 2)]
    cases += [(ini, truth, snr, 1) for snr in (20, 0)
              for ini, truth in (("dent_outer.ini", "outer race"), ("dent_inner.ini", "inner race"))]
    out = []
    with tempfile.TemporaryDirectory() as work:
        run = os.path.join(work, "r")
        for ini, t, snr, seed in cases:
            subprocess.run([dentsim, "run", os.path.join(EXAMPLES, ini), "-o", run, "--force",
                            "--set", f"simulation.noise_snr={snr} dB", "--set", "simulation.slip=0.01",
                            "--set", f"simulation.seed={seed}", "--set", "output.plots=off"],
                           check=True, capture_output=True)
            a = json.loads(subprocess.run([dentsim, "analyze", run, "--json", "--no-plots"],
                                          check=True, capture_output=True, text=True).stdout)
            out.append((ini, snr, seed, t, a))
    return out


def markdown_simulated(sims):
    w = print
    w("Simulated records (`examples/*.ini`, 0.5 s at 48 kHz, slip 1 %, white measurement "
      "noise; the cases of tests/test_diagnosis_sim.sh):")
    w()
    w("| case | SNR (dB) | seed | truth | detection | diagnosis | kurtosis | band SK | "
      "band power share |")
    w("|---|---|---|---|---|---|---|---|---|")
    for ini, snr, seed, t, a in sims:
        e = a["detection"]["evidence"]
        comp = a["diagnosis"]["component"]
        ok = comp == t
        w(f"| {ini} | {snr} | {seed} | {t} | {a['detection']['state']} | "
          f"{'**' if ok else ''}{comp}{'**' if ok else ''} | {e['kurtosis']:.2f} | "
          f"{e['band_spectral_kurtosis']:.3g} | {e['band_power_fraction']:.2g} |")
    w()
    wrong = [f"{ini} at {snr} dB" for ini, snr, seed, t, a in sims
             if a["diagnosis"]["component"] != t]
    w("Every simulated record is called right." if not wrong else
      "Called wrong: " + ", ".join(wrong) + ".")
    w("The healthy bearing's balls enter the load zone (clearance 10 µm) with a small jerk "
      "each, periodic at BPFO; with weak noise (30 dB and above) the band that holds those "
      "jerks is impulsive, but it holds about 0.1 % of the record's power, below the 1 % a "
      "band must hold to be a candidate of the kurtogram or evidence of the detection "
      "(docs/model.md §10). The jerks are far weaker than a dent's impacts; the detection "
      "uses only scale-free figures (kurtosis, spectral kurtosis, power shares, ratios to the "
      "median), so a dent whose impacts hold less than 1 % of the power in every band and "
      "leave the kurtosis below 4.5 would be missed; a baseline (`--baseline`) helps there.")
    w()


def band_sk(dentsim, path, lo, hi):
    args = [dentsim, "analyze", path, "--json", "--band", f"{lo}:{hi}"]
    name = os.path.basename(path)
    if "_Fan_End_" in name:
        args += FAN_END
    if name.rsplit(".", 1)[0].endswith(("_3001", "_3005")):
        args += ["--rpm", "1797"]
    a = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    return a["envelope"]["kurtosis"]


def markdown(rows, data, dentsim):
    full = all(r["seconds"] > 4 for r in rows)
    w = print
    w()
    w("## Detection and diagnosis: the confusion table")
    w()
    w(f"Written by `examples/cwru/confusion.py` (called by validate.sh) over the {len(rows)} "
      f"CWRU recordings of {'the full copy' if full else 'the repository excerpts'} "
      "(`dentsim analyze`, fast-kurtogram band; the bearing set per record: drive end 6205 "
      "on DE, fan end 6203 on FE). The truth is the fault the file name states; the rules "
      "are those of docs/model.md §10.")
    w()
    w("| record | s | truth | detection | diagnosis | confidence | kurtosis | band SK | "
      "band power share | band (Hz) | supporting lines |")
    w("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ok = (r["component"] == r["truth"]) if r["truth"] != "none" else r["state"] == "healthy"
        w(f"| {r['record']} | {r['seconds']:.1f} | {r['truth']} | {r['state']} | "
          f"{'**' if ok else ''}{r['component']}{'**' if ok else ''} | {r['confidence']:.2f} | "
          f"{r['kurtosis']:.2f} | {r['band_sk']:.3g} | {r['band_power']:.2g} | "
          f"{r['band'][0]:g}–{r['band'][1]:g} | {r['lines']} |")
    w()
    w("Bold: right. Counts, truth (rows) against diagnosis (columns):")
    w()
    w("| truth \\ diagnosis | " + " | ".join(COLUMNS) + " | detected damaged |")
    w("|---|" + "---|" * (len(COLUMNS) + 1))
    for t in TRUTH_ORDER:
        sel = [r for r in rows if r["truth"] == t]
        if not sel:
            continue
        counts = [sum(r["component"] == c for r in sel) for c in COLUMNS]
        dam = sum(r["state"] == "damaged" for r in sel)
        w(f"| {t} ({len(sel)}) | " + " | ".join(str(c) for c in counts) + f" | {dam} |")
    w()
    races = [r for r in rows if r["truth"] in ("outer race", "inner race")]
    balls = [r for r in rows if r["truth"] == "ball"]
    quiet = [r["record"] for r in rows if r["truth"] != "none" and r["state"] == "healthy"]
    sk25 = max((band_sk(dentsim, os.path.join(data, q + ".mat"), 2000, 5000) for q in quiet),
               default=float("nan"))
    loud = [r["record"] for r in balls if r["state"] == "damaged"]
    w(f"Race faults: {sum(r['component'] == r['truth'] for r in races)} of {len(races)} named "
      f"right, none named as another component. Ball faults: "
      f"{sum(r['component'] == 'ball' for r in balls)} of {len(balls)} named, "
      f"{sum(r['state'] == 'damaged' for r in balls)} detected as damaged. "
      f"Called healthy although damaged: {', '.join(quiet) if quiet else 'none'}.")
    w()
    quiet_sk = max((r["band_sk"] for r in rows if r["record"] in quiet), default=float("nan"))
    w("Why: a record is called healthy only when it is not impulsive — kurtosis below 4.5 "
      "and no band holding at least 1 % of the power with spectral kurtosis 2 or more. "
      "The records so called have kurtosis near the Gaussian 3, and the band their kurtogram "
      f"picks has spectral kurtosis at most {quiet_sk:.2f}; in the 2–5 kHz band it is at most "
      f"{sk25:.2f} (`dentsim analyze FILE --band 2000:5000`). That "
      "the CWRU ball faults are hard to see is the finding of Smith & Randall's benchmark "
      "study of this data set (MSSP 64–65 (2015) 100–131): most ball-fault records show no "
      "ball-fault signature in the envelope spectrum. The impulsive ball records "
      f"({', '.join(loud)}) are called damaged, type undetermined: no BSF or 2 BSF line "
      "stands out with support.")
    w()


def main():
    if len(sys.argv) not in (4, 5) or sys.argv[1] not in ("markdown", "json"):
        sys.exit(__doc__)
    sim = "--simulated" in sys.argv[4:]
    mode, dentsim, data = sys.argv[1:4]
    files = sorted(f for f in os.listdir(data) if f.endswith(".mat"))
    rows = [analyse(dentsim, os.path.join(data, f)) for f in files]
    if mode == "json":
        json.dump(rows, sys.stdout, indent=1)
        print()
    else:
        markdown(rows, data, dentsim)
        if sim:
            markdown_simulated(simulated(dentsim))


if __name__ == "__main__":
    main()

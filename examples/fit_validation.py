#!/usr/bin/python3
"""fit_validation.py — the sizing tables and figure of docs/validation.md.

usage: examples/fit_validation.py [--quick | --held-out] [-jN] [DENTSIM] [WORK]

  DENTSIM  the program (default: $DENTSIM, else build/dentsim)
  WORK     scratch directory (default: ${TMPDIR:-/tmp}/dentsim-fit)
  --quick  a few cases only, print the table, write nothing
  --held-out  the 24 held-out cases of docs/model.md §14.4 (another noise
           seed, 0.3 and 0.7 mm at 48 kHz, 1.5 mm at 12 kHz, 1 % slip, 20
           and 0 dB), print the table, write nothing
  -jN      run N cases at a time (default 1); the results do not depend on it

Simulated recordings (`dentsim run`, 2 s each, dents with the default
shoulder: 1 um at 20 um outside the rim) with known diameters across
0.2-2 mm, on both races, 2-DOF and 5-DOF, at 12 and 48 kHz, without slip or
noise, with 1 % slip at 20 dB and at 0 dB SNR, are sized by `dentsim fit`
(the model's model.type given, nothing else: the depth and the shoulder
height are estimated); then dents 2, 10 and 20 um deep, sized with the
depth estimated and with it assumed at 5 um (`--set dent.depth=5um`); then
1 mm dents with shoulders 0, 2 and 4 um high, sized with the shoulder
estimated and with it assumed at 1 um; then the CWRU records of the
repository (tests/data/cwru, 3 s excerpts) and, when present, the full
records of $DS_CWRU_DIR (default ../shared/data/cwru beside the checkout).
Between <!-- generated:fit_sizing --> and <!-- end:fit_sizing --> of
docs/validation.md the tables are replaced; the figure goes to
docs/figures/fit_passage.png (committed, since the page shows it).
Not run by ctest (about 10 minutes on one core); tests/test_fit.sh runs a
few of these cases.
"""
import json
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "validation.md")
FIG = os.path.join(ROOT, "docs", "figures", "fit_passage.png")
if "-h" in sys.argv[1:] or "--help" in sys.argv[1:]:
    print(__doc__.split("\n", 2)[2].split("\nSimulated")[0].rstrip())
    sys.exit(0)
args = [a for a in sys.argv[1:] if not a.startswith("-")]
JOBS = max([int(a[2:]) for a in sys.argv[1:] if re.fullmatch(r"-j\d+", a)] or [1])
QUICK = "--quick" in sys.argv
HELD_OUT = "--held-out" in sys.argv
DENTSIM = args[0] if args else os.environ.get("DENTSIM", os.path.join(ROOT, "build", "dentsim"))
WORK = args[1] if len(args) > 1 else os.path.join(os.environ.get("TMPDIR", "/tmp"), "dentsim-fit")
CWRU_FULL = os.environ.get("DS_CWRU_DIR", os.path.join(ROOT, "..", "shared", "data", "cwru"))

DIAMETERS = [0.2, 0.5, 1.0, 2.0]                       # mm
CONDITIONS = [("0", "off"), ("0.01", "20dB"), ("0.01", "0dB")]  # slip, noise_snr


def simulate(name, diam, race, model, rate, slip, snr, seed=None, depth_um=5, shoulder_um=1):
    d = os.path.join(WORK, name)
    sets = {"dent.diameter": f"{diam}mm", "dent.race": race, "model.type": model,
            "simulation.sample_rate": f"{rate}kHz", "simulation.slip": slip,
            "simulation.noise_snr": snr, "simulation.duration": "2s",
            "dent.depth": f"{depth_um}um",
            "dent.shoulder_height": f"{shoulder_um}um",
            "dent.shoulder_location": f"{diam / 2 + 0.02:g}mm"}
    if seed is not None:
        sets["simulation.seed"] = str(seed)
    cmd = [DENTSIM, "run", "--no-plots", "--force", "-o", d]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    subprocess.run(cmd, check=True, capture_output=True)
    return d


def fit(path, extra):
    p = subprocess.run([DENTSIM, "fit", path, "--json"] + extra, capture_output=True, text=True)
    if p.returncode:
        return {"error": p.stderr.strip()}
    return json.loads(p.stdout)


def samples_spanned(diam_mm, rate_khz, speed=1.7607):
    """Samples the passage spans: D / v_d at the rate (v_d of docs/model.md §5.7)."""
    return diam_mm * 1e-3 / speed * rate_khz * 1e3


def simulated_rows():
    rows = []
    cases = [(d, r, m, f, s, n) for d in DIAMETERS for r in ("outer", "inner")
             for m in ("2dof", "5dof") for f in (12, 48) for s, n in CONDITIONS]
    seed = None
    if QUICK:
        cases = cases[::9]
    if HELD_OUT:
        # not the development grid: other diameters, another noise seed
        cases = [(d, r, m, f, "0.01", n) for d, f in ((0.3, 48), (0.7, 48), (1.5, 12))
                 for r in ("outer", "inner") for m in ("2dof", "5dof") for n in ("20dB", "0dB")]
        seed = 7

    def one(case):
        diam, race, model, rate, slip, snr = case
        name = f"{race}_{model}_{rate}k_{diam}mm_{slip}_{snr}"
        d = simulate(name, diam, race, model, rate, slip, snr, seed)
        j = fit(d, ["--race", race, "--set", f"model.type={model}"])
        print(f"fit_validation: {name} done", file=sys.stderr)
        return (diam, race, model, rate, slip, snr, j, d)

    with ThreadPoolExecutor(max_workers=JOBS) as pool:
        rows = list(pool.map(one, cases))
    return rows


def grid_text(j, key):
    """A grid stage's value (key "depth" or "shoulder_height"): its interval
    (um) and the model's value, or why it is assumed."""
    if f"{key}_interval_m" in j:
        lo, hi = j[f"{key}_interval_m"]
        iv = f"≥ {lo * 1e6:.2f}" if j.get(f"{key}_is_lower_bound") else f"{lo * 1e6:.2f}–{hi * 1e6:.2f}"
        kept = ", prior kept" if j[f"{key}_source"] == "prior kept" else ""
        return f"{iv} (model {j[f'{key}_m'] * 1e6:.2f}{kept})"
    return f"{j[f'{key}_m'] * 1e6:g} assumed ({j[f'{key}_source']})"


def depth_text(j):
    return grid_text(j, "depth")


class GridTally:
    """One table of a grid stage's cases (key "depth" or "shoulder_height"),
    each fitted with the value estimated (est) and assumed: the diameter's
    errors against the truth t (m), the value's interval against its truth
    h_m (m), and the counts over the table."""

    def __init__(self, key):
        self.key = key
        self.n = self.within = self.inside_d = self.inside_h = self.within_assumed = self.estimated = 0

    def cells(self, t, h_m, est, assumed):
        """The row's cells from the diameter assumed to the truth inside,
        and the value's "inside?" cell; the case counted."""
        ea = assumed["diameter_m"] / t - 1
        e = est["diameter_m"] / t - 1
        lo, hi = est["diameter_interval_m"]
        ins = lo <= t <= hi
        if f"{self.key}_interval_m" in est:
            hlo, hhi = est[f"{self.key}_interval_m"]
            hin = hlo <= h_m <= hhi
            self.estimated += 1
            self.inside_h += hin
            hcell = "yes" if hin else "**no**"
        else:
            hcell = "n/a"
        self.n += 1
        self.within += abs(e) <= 0.10
        self.within_assumed += abs(ea) <= 0.10
        self.inside_d += ins and abs(e) <= 0.10
        return (f"{assumed['diameter_m'] * 1e3:.3f} | {100 * ea:+.1f} % | {est['diameter_m'] * 1e3:.3f} | "
                f"{lo * 1e3:.3f}–{hi * 1e3:.3f} | {100 * e:+.1f} % | {'yes' if ins else '**no**'}"), hcell


def fmt_sim(rows):
    out = ["| D (mm) | race | model | kHz | slip | SNR | samples | (a) mm | fit mm | interval mm | error | truth inside? | depth µm |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    ok = within = required = 0
    for diam, race, model, rate, slip, snr, j, _ in rows:
        span = samples_spanned(diam, rate)
        if "error" in j:
            out.append(f"| {diam} | {race} | {model} | {rate} | {slip} | {snr} | {span:.1f} | – | failed: {j['error']} | | | | |")
            continue
        t = diam * 1e-3
        lo, hi = j["diameter_interval_m"]
        err = j["diameter_m"] / t - 1
        inside = lo <= t <= hi
        if span >= 4:
            required += 1
            within += abs(err) <= 0.10
            ok += abs(err) <= 0.10 and inside
        out.append(f"| {diam} | {race} | {model} | {rate} | {slip} | {snr} | {span:.1f} | "
                   f"{j['signal_diameter_m'] * 1e3:.3f} | {j['diameter_m'] * 1e3:.3f} | "
                   f"{lo * 1e3:.3f}–{hi * 1e3:.3f} | {100 * err:+.1f} % | {'yes' if inside else '**no**'} | "
                   f"{depth_text(j)} |")
    out.append("")
    out.append(f"Cases whose passage spans at least 4 samples: {required}; within 10 %: {within}; "
               f"within 10 % with the truth inside the interval: {ok}.")
    return out


DEPTH_DIAMETERS = [0.5, 1.0, 2.0]   # mm
DEPTHS = [2, 10, 20]                 # um, against the default 5 the grid above has
DEPTH_SETUPS = [("outer", "2dof", 48), ("inner", "5dof", 12)]  # 1 % slip, 20 dB


def depth_rows():
    """Dents of other depths than the default, fitted with the depth
    estimated and with it assumed at 5 um."""
    cases = [(d, h, r, m, f) for d in DEPTH_DIAMETERS for h in DEPTHS for r, m, f in DEPTH_SETUPS]
    if QUICK:
        cases = cases[::5]

    def one(case):
        diam, h, race, model, rate = case
        name = f"depth{h}_{race}_{model}_{rate}k_{diam}mm"
        d = simulate(name, diam, race, model, rate, "0.01", "20dB", depth_um=h)
        base = ["--race", race, "--set", f"model.type={model}"]
        est = fit(d, base)
        assumed = fit(d, base + ["--set", "dent.depth=5um"])
        print(f"fit_validation: {name} done", file=sys.stderr)
        return case + (est, assumed)

    with ThreadPoolExecutor(max_workers=JOBS) as pool:
        return list(pool.map(one, cases))


def fmt_depth(rows):
    out = ["| D (mm) | depth (µm) | race | model | kHz | samples | fit mm, depth assumed 5 µm | error | fit mm, depth estimated | interval mm | error | truth inside? | depth µm (interval) | depth inside? |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    g = GridTally("depth")
    for diam, h, race, model, rate, est, assumed in rows:
        span = samples_spanned(diam, rate)
        if "error" in est or "error" in assumed:
            out.append(f"| {diam} | {h} | {race} | {model} | {rate} | {span:.1f} | failed: {est.get('error') or assumed.get('error')} | | | | | | | |")
            continue
        sizes, hcell = g.cells(diam * 1e-3, h * 1e-6, est, assumed)
        out.append(f"| {diam} | {h} | {race} | {model} | {rate} | {span:.1f} | {sizes} | {depth_text(est)} | {hcell} |")
    out.append("")
    out.append(f"Cases: {g.n}. Diameter within 10 % with the depth assumed at 5 µm: {g.within_assumed}; "
               f"with it estimated: {g.within} ({g.inside_d} with the truth inside the interval); "
               f"the depth inside its interval: {g.inside_h} of the {g.estimated} whose passage "
               f"resolves it (4 samples or more).")
    return out


SHOULDERS = [0, 2, 4]                                    # um, against the default 1
SHOULDER_SETUPS = [(r, m, f) for r in ("outer", "inner") for m, f in (("2dof", 48), ("5dof", 12))]


def shoulder_rows():
    """1 mm dents with other shoulders than the default, fitted with the
    shoulder height estimated and with it assumed at 1 um."""
    cases = [(h, r, m, f) for h in SHOULDERS for r, m, f in SHOULDER_SETUPS]
    if QUICK:
        cases = cases[::5]

    def one(case):
        h, race, model, rate = case
        name = f"shoulder{h}_{race}_{model}_{rate}k"
        d = simulate(name, 1.0, race, model, rate, "0.01", "20dB", shoulder_um=h)
        base = ["--race", race, "--set", f"model.type={model}"]
        est = fit(d, base)
        assumed = fit(d, base + ["--set", "dent.shoulder_height=1um"])
        print(f"fit_validation: {name} done", file=sys.stderr)
        return case + (est, assumed)

    with ThreadPoolExecutor(max_workers=JOBS) as pool:
        return list(pool.map(one, cases))


def fmt_shoulder(rows):
    out = ["| H_s (µm) | race | model | kHz | fit mm, H_s assumed 1 µm | error | fit mm, H_s estimated | interval mm | error | truth inside? | H_s µm (interval) | H_s inside? | depth µm |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    g = GridTally("shoulder_height")
    for h, race, model, rate, est, assumed in rows:
        if "error" in est or "error" in assumed:
            out.append(f"| {h} | {race} | {model} | {rate} | failed: {est.get('error') or assumed.get('error')} | | | | | | | | |")
            continue
        sizes, hcell = g.cells(1e-3, h * 1e-6, est, assumed)
        out.append(f"| {h} | {race} | {model} | {rate} | {sizes} | {grid_text(est, 'shoulder_height')} | {hcell} | "
                   f"{depth_text(est)} |")
    out.append("")
    out.append(f"Cases: {g.n}. Diameter within 10 % with the shoulder assumed at 1 µm: {g.within_assumed}; "
               f"with it estimated: {g.within} ({g.inside_d} with the truth inside the interval); "
               f"the shoulder height inside its interval: {g.inside_h} of the {g.estimated} where it "
               f"was estimated (the others: not determined, or too few samples).")
    return out


def smallest_resolvable(rows):
    out = []
    for rate in (12, 48):
        good = sorted({r[0] for r in rows if r[3] == rate and "error" not in r[6]
                       and all(abs(q[6].get("diameter_m", 0) / (q[0] * 1e-3) - 1) <= 0.10
                               for q in rows if q[0] == r[0] and q[3] == rate)})
        s = f"{good[0]} mm" if good else "none of the grid"
        out.append(f"- {rate} kHz: smallest diameter of the grid sized within 10 % in every case "
                   f"(both races, both models, all three conditions): {s}; one sample of travel "
                   f"is {1.7607 / (rate * 1e3) * 1e3:.3f} mm, 4 samples {4 * 1.7607 / (rate * 1e3) * 1e3:.3f} mm.")
    return out


def cwru_rows():
    inch = 25.4e-3
    recs = []
    for base, label in ((os.path.join(ROOT, "tests", "data", "cwru"), "excerpt (3 s)"),
                        (CWRU_FULL, "full record")):
        if not os.path.isdir(base):
            continue
        for f in sorted(os.listdir(base)):
            m = re.match(r"(12k|48k)_(Drive|Fan)_End_(IR|OR)(\d{3})", f)
            if not m:
                continue
            race = "inner" if m.group(3) == "IR" else "outer"
            extra = ["--race", race, "--set", "model.type=5dof"]
            if m.group(2) == "Fan":
                extra += ["--channel", "FE", "--set", "bearing.balls=8",
                          "--set", "bearing.ball_diameter=6.746mm",
                          "--set", "bearing.pitch_diameter=28.50mm"]
            j = fit(os.path.join(base, f), extra)
            recs.append((f, label, race, int(m.group(4)) * 1e-3 * inch, j))
            print(f"fit_validation: {f} ({label}) done", file=sys.stderr)
    out = ["| record | length | race | seeded (mm) | (a) mm | fit mm | interval mm | fit / seeded | misfit |",
           "|---|---|---|---|---|---|---|---|---|"]
    for f, label, race, seeded, j in recs:
        if "error" in j:
            out.append(f"| {f} | {label} | {race} | {seeded * 1e3:.3f} | – | failed: {j['error']} | | | |")
            continue
        lo, hi = j["diameter_interval_m"]
        out.append(f"| {f} | {label} | {race} | {seeded * 1e3:.3f} | {j['signal_diameter_m'] * 1e3:.3f} | "
                   f"{j['diameter_m'] * 1e3:.3f} | {lo * 1e3:.3f}–{hi * 1e3:.3f} | "
                   f"{j['diameter_m'] / seeded:.2f} | {j['misfit']:.3f} |")
    return out


def figure(rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    pick = [r for r in rows if r[0] == 1.0 and r[1] == "outer" and r[2] == "5dof"
            and r[3] == 48 and r[5] == "20dB" and "error" not in r[6]]
    if not pick:
        return None
    j = pick[0][6]
    a, m = j["averaged_passage"], j["fitted_passage"]
    fs = j["sample_rate_hz"]
    t = [1e3 * k / fs for k in range(len(a))]
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(t, a, lw=1.0, label="averaged passage (recording)")
    ax.plot(t, m, lw=1.0, ls="--", label=f"fitted model, D = {j['diameter_m'] * 1e3:.3f} mm")
    ax.set_xlabel("time in the passage (ms)")
    ax.set_ylabel("envelope (m/s²)")
    ax.set_title("1 mm outer-race dent, 5-DOF, 48 kHz, slip 1 %, 20 dB", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(FIG), exist_ok=True)
    fig.savefig(FIG, dpi=110)
    return pick[0]


def main():
    if not os.access(DENTSIM, os.X_OK):
        sys.exit(f"fit_validation.py: no program at {DENTSIM}")
    if os.path.realpath(WORK) in ("/", ROOT, os.path.expanduser("~")):
        sys.exit(f"fit_validation.py: refusing WORK={WORK}")
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    rows = simulated_rows()
    body = ["Written by `examples/fit_validation.py` (do not edit by hand).", "",
            "### Simulated recordings", ""] + fmt_sim(rows) + [""] + smallest_resolvable(rows)
    if not HELD_OUT:
        body += ["", "### Dents of other depths", "",
                 "The grid above has the default depth, 5 µm. Here the recordings' dents are 2, 10 "
                 "and 20 µm deep (shoulder as above; 1 % slip, 20 dB, 2 s), fitted as above "
                 "(the depth estimated, docs/model.md §14.5) and with `--set dent.depth=5um` "
                 "(the depth assumed, as before the depth was estimated).", ""] + fmt_depth(depth_rows())
        body += ["", "### Shoulders", "",
                 "The grids above have the default shoulder, 1 µm high. Here the recordings' 1 mm "
                 "dents have shoulders 0 (none), 2 and 4 µm high (crest 20 µm outside the rim, "
                 "depth 5 µm; 1 % slip, 20 dB, 2 s), fitted as above (the depth, then the "
                 "shoulder height estimated, docs/model.md §14.6) and with "
                 "`--set dent.shoulder_height=1um` (the shoulder assumed, as before it was "
                 "estimated).", ""] + fmt_shoulder(shoulder_rows())
    if QUICK or HELD_OUT:
        print("\n".join(body))
        return
    body += ["", "### CWRU records", ""] + cwru_rows()
    fig = figure(rows)
    if fig:
        body += ["", "![averaged passage and fitted model](figures/fit_passage.png)"]
    with open(DOC) as f:
        text = f.read()
    pat = re.compile(r"(<!-- generated:fit_sizing -->\n).*?(<!-- end:fit_sizing -->)", re.S)
    if not pat.search(text):
        sys.exit("fit_validation.py: docs/validation.md has no fit_sizing block")
    text = pat.sub(lambda m: m.group(1) + "\n".join(body) + "\n" + m.group(2), text)
    with open(DOC, "w") as f:
        f.write(text)
    shutil.rmtree(WORK, ignore_errors=True)


if __name__ == "__main__":
    main()

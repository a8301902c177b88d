#!/usr/bin/python3
"""study_tables.py — write docs/study.md from the outputs of examples/study.sh.

usage: study_tables.py WORK [SECONDS] > docs/study.md

WORK is the scratch directory of study.sh (profile/, run/, sweep/); SECONDS
the wall time of the simulations, quoted in the text.  Every number in the
document is read here from the program's own outputs (profile --json,
summary.json, forces.csv, signal.csv, spectrum.csv, sweep results.csv), and
every comparative sentence ("raises ... from A to B") is worded from those
numbers, so the text stays true when the study is regenerated.
"""
import csv
import json
import math
import os
import sys

import numpy as np

WORK = sys.argv[1]
SECONDS = sys.argv[2] if len(sys.argv) > 2 else None
FIG = "study"  # figures, relative to docs/

RACES = [("outer", "dent_outer"), ("inner", "dent_inner")]
ENVS = [("on", "finite ball (envelope on)"), ("off", "point contact (envelope off)")]


# ---------------------------------------------------------------- helpers
def load_json(*parts):
    with open(os.path.join(WORK, *parts)) as f:
        return json.load(f)


def g(x, digits=3):
    """A number with `digits` significant figures, no exponent for the
    magnitudes of this study."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if x == 0:
        return "0"
    mag = int(math.floor(math.log10(abs(x))))
    dec = max(0, digits - 1 - mag)
    return f"{x:.{dec}f}"


def um(x):
    return g(x * 1e6)


def mm(x):
    return g(x * 1e3)


def change(a, b, unit, verb_up="raises", verb_down="lowers"):
    """'raises X from a to b unit' or 'lowers X ...' (the caller supplies X)."""
    if b > a:
        return verb_up, f"from {g(a)} to {g(b)} {unit}"
    if b < a:
        return verb_down, f"from {g(a)} to {g(b)} {unit}"
    return "leaves", f"at {g(a)} {unit}"


def trend(xs, ys, xunit, xscale, yunit):
    """Describe how ys follows xs in words and numbers."""
    xs = [x * xscale for x in xs]
    d = np.diff(ys)
    lo, hi = min(ys), max(ys)
    tol = 1e-4 * max(abs(hi), abs(lo), 1e-300)  # below the 3 digits shown
    span = f"{g(xs[0])} to {g(xs[-1])} {xunit}"
    if hi - lo < 1e-3 * max(abs(hi), abs(lo), 1e-300):
        return f"stays at {g(ys[0])} {yunit} over {span}"
    if np.all(d >= -tol):
        return f"rises from {g(ys[0])} to {g(ys[-1])} {yunit} over {span}"
    if np.all(d <= tol):
        return f"falls from {g(ys[0])} to {g(ys[-1])} {yunit} over {span}"
    imax = int(np.argmax(ys))
    imin = int(np.argmin(ys))
    return (f"goes from {g(ys[0])} to {g(ys[-1])} {yunit} over {span}, not monotonically "
            f"(largest {g(ys[imax])} at {g(xs[imax])} {xunit}, smallest {g(ys[imin])} "
            f"at {g(xs[imin])} {xunit})")


def read_results(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"study_tables.py: {path} has no rows")
    return rows


def split_env(rows, key):
    """{'on': (xs, rows), 'off': (xs, rows)} ordered by the varied key."""
    out = {}
    for env in ("on", "off"):
        sel = sorted((r for r in rows if r["dent.ball_envelope"] == env), key=lambda r: float(r[key]))
        out[env] = ([float(r[key]) for r in sel], sel)
    return out


def col(rows, name):
    return [float(r[name]) for r in rows]


def image(name, alt):
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", FIG, name)
    if not os.path.exists(path):
        raise SystemExit(f"study_tables.py: missing figure docs/{FIG}/{name}")
    return f"![{alt}]({FIG}/{name})"


out = []


def w(s=""):
    out.append(s)


# ---------------------------------------------------------------- inputs
prof = {}
for race, cfg in RACES:
    for sh, suffix in (("with", ""), ("without", "_no_shoulder")):
        for env, _ in ENVS:
            prof[(race, sh, env)] = load_json("profile", f"{cfg}{suffix}_env_{env}.json")["dents"][0]

runs = {}
for race, cfg in RACES:
    for sh, suffix in (("with", ""), ("without", "_no_shoulder")):
        for env, _ in ENVS:
            runs[(race, sh, env)] = f"{cfg}{suffix}_env_{env}"
healthy = load_json("run", "healthy", "summary.json")
summ = {k: load_json("run", v, "summary.json") for k, v in runs.items()}
base = summ[("outer", "with", "on")]
cfg0 = base["config"]
dent0 = cfg0["dents"][0]
freqs = base["frequencies"]


def passage(key):
    """Numbers of the first loaded dent passage, the one the waveform zoom
    and the force plot show: t_p = k / BPFO, the first k after settling +
    1 ms (the ball passes the load-zone centre, where the study's dents sit
    at t_p; see examples/dent_inner.ini).  Returns the ball force range of the
    ball with the largest change in the window t_p ± 0.6 ms and the width
    of the main acceleration pulse (samples with |ax| >= half its peak)."""
    d = os.path.join(WORK, "run", runs[key])
    s = summ[key]
    settle = s["config"]["simulation"]["settle_time_s"]
    fs = s["sample_rate_hz"]
    bpfo = s["frequencies"]["bpfo_hz"]
    tp = math.ceil((settle + 1e-3) * bpfo) / bpfo
    sig = np.loadtxt(os.path.join(d, "signal.csv"), delimiter=",", skiprows=1, usecols=(0, 3))
    frc = np.loadtxt(os.path.join(d, "forces.csv"), delimiter=",", skiprows=1)
    win = (sig[:, 0] >= tp - 6e-4) & (sig[:, 0] <= tp + 6e-4)
    ax = np.abs(sig[win, 1])
    k = int(np.argmax(ax))
    half = ax >= 0.5 * ax[k]
    i0 = k
    while i0 > 0 and half[i0 - 1]:
        i0 -= 1
    i1 = k
    while i1 < len(half) - 1 and half[i1 + 1]:
        i1 += 1
    fw = (frc[:, 0] >= tp - 6e-4) & (frc[:, 0] <= tp + 6e-4)
    q = frc[fw, 1:]
    j = int(np.argmax(q.max(axis=0) - q.min(axis=0)))
    return {"tp": tp, "peak": float(ax[k]), "width": (i1 - i0 + 1) / fs,
            "qmin": float(q[:, j].min()), "qmax": float(q[:, j].max()),
            "q0": float(q[0, j])}


pas = {k: passage(k) for k in runs}


def spectrum_numbers(key):
    return spectrum_numbers_dir(os.path.join(WORK, "run", runs[key]))


def spectrum_numbers_dir(d):
    sp = np.loadtxt(os.path.join(d, "spectrum.csv"), delimiter=",", skiprows=1)
    i = int(np.argmax(sp[:, 1]))
    hi = sp[:, 0] > 2000.0
    j = int(np.argmax(np.where(hi, sp[:, 1], -1.0)))
    return {"f_max": sp[i, 0], "a_max": sp[i, 1], "f_hi": sp[j, 0], "a_hi": sp[j, 1]}


spec = {k: spectrum_numbers(k) for k in runs}


def fault_line(s):
    a = s["analysis"]
    name = "bpfo" if s["config"]["dents"][0]["race"] == "outer" else "bpfi"
    return name, a["envelope"]["lines"][name]


# ---------------------------------------------------------------- header
w("# The study: dents with and without shoulder, and the effects of dent size")
w()
w("<!-- Generated by examples/study.sh (tables and text by examples/study_tables.py")
w("     from the program's outputs); do not edit by hand: run")
w("     `examples/study.sh build/dentsim` to regenerate this file and docs/study/. -->")
w()
w("This is the study of issue 6, answered by `dentsim` itself: every figure is a plot the")
w("program writes (`dentsim profile`, `dentsim run`, `dentsim sweep`), every number below")
w("is read from its outputs. The configurations are in `examples/` (`dent_outer.ini`,")
w("`dent_outer_no_shoulder.ini`, `dent_inner.ini`, `dent_inner_no_shoulder.ini`,")
w("`healthy.ini`, `sweep_base.ini`, `sweep_diameter_no_shoulder.ini`); each run and each")
w("sweep is repeated with the finite-ball envelope on (the ball of radius D/2 rolls over the")
w("dent and its centre follows the envelope e(s) of the race profile) and off (point")
w("contact: the contact follows the raw profile z(s), the paper's model), because the two")
w("differ qualitatively.")
w("The figures are not committed: `examples/study.sh` writes them into docs/study/, next to")
w("this page, where the links below find them.")
if SECONDS is not None:
    w(f"The simulations of the whole study took {SECONDS} s of wall time (2 threads for the sweeps).")
w()
bear = cfg0["bearing"]
op = cfg0["operation"]
w("**Reference case.** A 6205 deep-groove ball bearing (Z = {}, D = {} mm, d_m = {} mm, "
  "diametral clearance {} µm) at {} rpm under F_r = {} N on a {} model "
  "(m = {} kg, c = {} N s/m); one dent at the centre of the load zone: diameter "
  "D_d = {} mm, depth H_d = {} µm, shoulder height H_s = {} µm at s_s = {} mm from the "
  "centre, shoulder decay length ℓ_s = {} µm. Fault frequencies: BPFO = {} Hz, "
  "BPFI = {} Hz, shaft {} Hz. Single runs record {} s at {} kHz after {} ms of settling; "
  "sweep cases record {} s.".format(
      bear["balls"], mm(bear["ball_diameter_m"]), mm(bear["pitch_diameter_m"]),
      um(bear["clearance_m"]), g(op["speed_rad_per_s"] * 60 / (2 * math.pi), 4), g(op["radial_load_N"]),
      cfg0["model"]["type"], g(cfg0["model"]["mass_kg"]), g(cfg0["model"]["damping_N_s_per_m"]),
      mm(dent0["diameter_m"]), um(dent0["depth_m"]), um(dent0["shoulder_height_m"]),
      mm(dent0["shoulder_location_m"]), um(dent0["shoulder_width_m"]),
      g(freqs["bpfo_hz"], 4), g(freqs["bpfi_hz"], 4), g(freqs["shaft_hz"], 4),
      g(cfg0["simulation"]["duration_s"]), g(base["sample_rate_hz"] / 1e3),
      g(cfg0["simulation"]["settle_time_s"] * 1e3),
      g(load_json("sweep", "depth", "sweep.json")["base"]["simulation"]["duration_s"])))
w()

# ---------------------------------------------------------------- summary
po = prof[("outer", "with", "on")]
pon = prof[("outer", "without", "on")]
so, son = summ[("outer", "with", "on")], summ[("outer", "without", "on")]
sf, sfn = summ[("outer", "with", "off")], summ[("outer", "without", "off")]
dep = split_env(read_results(os.path.join(WORK, "sweep", "depth", "results.csv")), "dent.depth")
w("## Main findings")
w()
w(f"- **The ball does not reach the bottom of a narrow dent.** With the envelope on, the "
  f"centre of the ball (rolling radius R_x = {mm(po['rolling_radius'])} mm on the outer race) "
  f"sinks only to {um(po['deepest'])} µm in the reference dent (H_d = {um(dent0['depth_m'])} µm): it "
  f"rests on the shoulders' inner flanks at the dent's rims (s = ±D_d/2), between the crests. Without shoulder it sinks to {um(pon['deepest'])} µm, "
  f"the chord drop of the {mm(dent0['diameter_m'])} mm opening.")
xs, rs = dep["on"]
pk = col(rs, "peak")
w(f"- **Hence, with the envelope on, deepening the dent beyond its chord drop (below the "
  f"{um(-po['deepest'])} µm the ball reaches) changes "
  f"nothing:** the peak acceleration is {g(pk[-1])} m/s² for every depth from "
  f"{um(next(x for x, p in zip(xs, pk) if all(abs(q - pk[-1]) <= 1e-3 * pk[-1] for q in pk[xs.index(x):])))} µm "
  f"to {um(xs[-1])} µm. With point contact the peak {trend(dep['off'][0], col(dep['off'][1], 'peak'), 'µm', 1e6, 'm/s²')}.")
v, r = change(son["stats"]["ax"]["peak"], so["stats"]["ax"]["peak"], "m/s²")
v2, r2 = change(son["max_ball_force_N"], so["max_ball_force_N"], "N")
w(f"- **The shoulder** (finite ball, outer race) {v} the peak acceleration {r} and {v2} the "
  f"largest ball force {r2} (healthy bearing: {g(healthy['max_ball_force_N'])} N); "
  f"with point contact it {change(sfn['stats']['ax']['peak'], sf['stats']['ax']['peak'], 'm/s²')[0]} "
  f"the peak {change(sfn['stats']['ax']['peak'], sf['stats']['ax']['peak'], 'm/s²')[1]} and the force "
  f"{change(sfn['max_ball_force_N'], sf['max_ball_force_N'], 'N')[1]}.")
w(f"- **The contact model matters more than the shoulder:** for the reference dent, point "
  f"contact gives a peak of {g(sf['stats']['ax']['peak'])} m/s² and an RMS of "
  f"{g(sf['stats']['ax']['rms'])} m/s², the finite ball {g(so['stats']['ax']['peak'])} and "
  f"{g(so['stats']['ax']['rms'])} m/s²; the finite ball's main acceleration pulse is "
  f"{g(pas[('outer', 'with', 'on')]['width'] * 1e6)} µs wide at half height, the point "
  f"contact's {g(pas[('outer', 'with', 'off')]['width'] * 1e6)} µs.")
verd = {k: s["analysis"]["verdict_label"] for k, s in summ.items()}
ok_verdict = all((v == "outer race") == (k[0] == "outer") for k, v in verd.items())
w(f"- **Diagnosis:** the envelope analysis names the dented race in "
  f"{sum((v == 'outer race') == (k[0] == 'outer') for k, v in verd.items())} of the {len(verd)} runs"
  + ("." if ok_verdict else " (see section 3 for the exceptions)."))
w()

# ---------------------------------------------------------------- 1. profiles
w("## 1. The dent profile, raw and as seen by the ball")
w()
w("`dentsim profile` tabulates the raw race profile z(s) (a point contact follows it) and "
  "the envelope e(s) on which the centre of the finite ball rides (ball envelope on). "
  "s is the arc length from the dent centre along the race; deviations are radial, "
  "negative into the race. The chord drop is R_x − √(R_x² − a²), a = D_d/2, the depth "
  "a ball of rolling radius R_x sinks into a sharp-edged opening of width D_d.")
w()
w("| race | shoulder | R_x (mm) | deepest z (µm) | deepest e (µm) | chord drop (µm) | crest of z (µm) at s (mm) | crest of e (µm) at s (mm) | disturbed width, e (mm) | crossing time, e (µs) |")
w("|---|---|---|---|---|---|---|---|---|---|")
for race, _ in RACES:
    for sh in ("with", "without"):
        pz, pe = prof[(race, sh, "off")], prof[(race, sh, "on")]
        R = pe["rolling_radius"]
        a = summ[(race, sh, "on")]["config"]["dents"][0]["diameter_m"] / 2
        chord = R - math.sqrt(R * R - a * a)
        cz = f"{um(pz['crest_lead'])} at ±{mm(abs(pz['crest_lead_s']))}" if pz["crest_lead"] > 1e-12 else "none"
        ce = f"{um(pe['crest_lead'])} at ±{mm(abs(pe['crest_lead_s']))}" if pe["crest_lead"] > 1e-12 else "none"
        w(f"| {race} | {sh} | {mm(R)} | {um(pz['deepest'])} | {um(pe['deepest'])} | {um(chord)} | {cz} | {ce} | "
          f"{mm(pe['disturbed_width'])} | {g(pe['crossing_time'] * 1e6)} |")
w()
for race, _ in RACES:
    pe, pen = prof[(race, "with", "on")], prof[(race, "without", "on")]
    pz = prof[(race, "with", "off")]
    a = dent0["diameter_m"] / 2
    R = pe["rolling_radius"]
    chord = R - math.sqrt(R * R - a * a)
    w(f"{image(f'profile_{race}_shoulder.png', f'profile, {race} race, with shoulder')}")
    w()
    w(f"*{race.capitalize()} race, with shoulder.* The raw profile (grey) reaches "
      f"{um(pz['deepest'])} µm and has its rim crests of {um(pz['crest_lead'])} µm at "
      f"s = ±{mm(abs(pz['crest_lead_s']))} mm; the ball centre (red) rides over each crest on a "
      f"circle of radius R_x = {mm(R)} mm, touches the crests at their top "
      f"({um(pe['crest_lead'])} µm) and between them sinks only to {um(pe['deepest'])} µm "
      f"({g(100 * pe['deepest'] / pz['deepest'], 2)} % of the raw depth), with a kink at s = 0 where it "
      f"stops pivoting on one rim and starts on the other. The ball is disturbed over "
      f"{mm(pe['disturbed_width'])} mm, {g(pe['crossing_time'] * 1e6)} µs at the rolling speed.")
    w()
    w(f"{image(f'profile_{race}_no_shoulder.png', f'profile, {race} race, without shoulder')}")
    w()
    w(f"*{race.capitalize()} race, without shoulder.* The ball bridges the {mm(dent0['diameter_m'])} mm "
      f"opening: its centre sinks to {um(pen['deepest'])} µm, the chord drop {um(chord)} µm of a "
      f"circle of radius {mm(R)} mm, instead of the {um(prof[(race, 'without', 'off')]['deepest'])} µm "
      f"of the raw profile; the disturbance is {mm(pen['disturbed_width'])} mm "
      f"({g(pen['crossing_time'] * 1e6)} µs) wide, {g(pe['disturbed_width'] / pen['disturbed_width'], 2)} times "
      f"narrower than with shoulder."
      + (" The inner race curves away from the ball (smaller R_x), so the ball sinks deeper "
         "there than on the outer race." if race == "inner" else ""))
    w()
w("With the envelope off, e = z: the point contact follows the full depth and the full "
  "steepness of the dent and of the shoulder flanks (their slope is H_s/ℓ_s at the crest), "
  "so the point-contact model sees a deeper dent and steeper flanks than the finite ball, "
  "and gives the larger forces and accelerations of section 2.")
w()

# ---------------------------------------------------------------- 2. time domain
w("## 2. Acceleration of a dent passage")
w()
w("`dentsim run` of each dent, with and without shoulder, on each race, with the finite "
  "ball and with point contact (`output.forces = on`). The waveform plots show the whole "
  "record and a zoom on the first loaded dent passage after settling (at "
  f"t = {g(pas[('outer', 'with', 'on')]['tp'] * 1e3, 4)} ms); the force plots the contact force of the ball "
  "that crosses the dent there, against its healthy static load. 'Pulse' is the width of the "
  "main acceleration pulse of that passage (samples with |a_x| at least half its peak, at "
  f"{g(base['sample_rate_hz'] / 1e3)} kHz, so resolved to {g(1e6 / base['sample_rate_hz'])} µs); Q range is the smallest and largest force of that ball "
  "during the passage.")
w()
w("| race | shoulder | contact | RMS (m/s²) | peak (m/s²) | p2p (m/s²) | crest | kurtosis | largest ball force (N) | Q range in passage (N) | pulse (µs) |")
w("|---|---|---|---|---|---|---|---|---|---|---|")
hs = healthy["stats"]["ax"]
w(f"| healthy | – | – | {g(hs['rms'])} | {g(hs['peak'])} | {g(hs['p2p'])} | {g(hs['crest'])} | "
  f"{g(hs['kurtosis'])} | {g(healthy['max_ball_force_N'])} | – | – |")
for race, _ in RACES:
    for env, envname in ENVS:
        for sh in ("with", "without"):
            s = summ[(race, sh, env)]["stats"]["ax"]
            p = pas[(race, sh, env)]
            w(f"| {race} | {sh} | {'finite ball' if env == 'on' else 'point'} | {g(s['rms'])} | {g(s['peak'])} | "
              f"{g(s['p2p'])} | {g(s['crest'])} | {g(s['kurtosis'])} | {g(summ[(race, sh, env)]['max_ball_force_N'])} | "
              f"{g(p['qmin'])} – {g(p['qmax'])} | {g(p['width'] * 1e6)} |")
w()
for race, _ in RACES:
    for env, envname in ENVS:
        a, b = summ[(race, "without", env)], summ[(race, "with", env)]
        pa, pb = pas[(race, "without", env)], pas[(race, "with", env)]
        sa, sb = a["stats"]["ax"], b["stats"]["ax"]
        w(f"### {race.capitalize()} race, {envname}")
        w()
        w("| with shoulder | without shoulder |")
        w("|---|---|")
        n = f"{race}_env_{env}"
        nn = f"{race}_no_shoulder_env_{env}"
        w(f"| {image(f'waveform_{n}.png', 'waveform with shoulder')} | {image(f'waveform_{nn}.png', 'waveform without shoulder')} |")
        w(f"| {image(f'force_{n}.png', 'ball force with shoulder')} | {image(f'force_{nn}.png', 'ball force without shoulder')} |")
        w()
        v1, t1 = change(sa["peak"], sb["peak"], "m/s²")
        v2, t2 = change(sa["rms"], sb["rms"], "m/s²")
        v3, t3 = change(sa["kurtosis"], sb["kurtosis"], "")
        v4, t4 = change(a["max_ball_force_N"], b["max_ball_force_N"], "N")
        w(f"The shoulder {v1} the peak acceleration {t1}, {v2} the RMS {t2}, {v3} the kurtosis "
          f"{t3.strip()} and {v4} the largest ball force {t4} (healthy {g(healthy['max_ball_force_N'])} N). "
          f"In the passage shown, the ball's force goes from {g(pb['q0'])} N through "
          f"{g(pb['qmin'])}–{g(pb['qmax'])} N with shoulder and {g(pa['qmin'])}–{g(pa['qmax'])} N "
          f"without; the main acceleration pulse is {g(pb['width'] * 1e6)} µs wide with shoulder and "
          f"{g(pa['width'] * 1e6)} µs without."
          + (" The force plots show the two shoulder maxima (the ball climbs each rim crest) "
             "around the unloading in the dent." if env == "on" and race == "outer" else "")
          + (" With point contact the ball unloads much further inside the dent (it follows the "
             f"full {um(dent0['depth_m'])} µm) and is struck on the exit flank." if env == "off" else "")
          + (" On the inner race the dent passes through the load zone once per shaft "
             "revolution, so the impacts are modulated at the shaft frequency "
             f"({g(freqs['shaft_hz'], 4)} Hz) in the whole-record panel." if race == "inner" else ""))
        w()

# ---------------------------------------------------------------- 3. spectra
w("## 3. Amplitude and envelope spectra")
w()
w("The amplitude spectrum of a_x (`spectrum.png`) and the squared-envelope spectrum "
  "(`envelope.png`) of the same runs. The envelope band is chosen by the program "
  "(kurtogram); the fault line is the envelope-spectrum line at the dented race's fault "
  "frequency (BPFO for the outer race, BPFI for the inner race), 'ratio' its height over "
  "the local median of the envelope spectrum; the verdict is the program's diagnosis "
  "(`analysis.verdict` of summary.json). 'Largest line' is the highest line of the "
  "amplitude spectrum (the shaft's resonance on the Hertz contacts), 'above 2 kHz' the "
  "highest line of the impulse lobes.")
w()
w("| race | shoulder | contact | largest line (Hz, m/s²) | above 2 kHz (Hz, m/s²) | envelope band (kHz) | fault line expected (Hz) | found (Hz) | amplitude (m²/s⁴) | ratio | verdict |")
w("|---|---|---|---|---|---|---|---|---|---|---|")
hname, hline = "bpfo", healthy["analysis"]["envelope"]["lines"]["bpfo"]
for race, _ in RACES:
    for env, _ in ENVS:
        for sh in ("with", "without"):
            s = summ[(race, sh, env)]
            sp = spec[(race, sh, env)]
            name, line = fault_line(s)
            band = s["analysis"]["envelope"]["band_hz"]
            w(f"| {race} | {sh} | {'finite ball' if env == 'on' else 'point'} | {g(sp['f_max'], 4)}, {g(sp['a_max'])} | "
              f"{g(sp['f_hi'], 4)}, {g(sp['a_hi'])} | {g(band[0] / 1e3)}–{g(band[1] / 1e3)} | "
              f"{name.upper()} {g(line['expected_hz'], 4)} | {g(line['hz'], 4)} | {g(line['amplitude'])} | "
              f"{g(line['ratio_to_median'])} | {s['analysis']['verdict_label']} |")
hsp = spectrum_numbers_dir(os.path.join(WORK, "run", "healthy"))
w(f"| healthy | – | – | {g(hsp['f_max'], 4)}, {g(hsp['a_max'])} | {g(hsp['f_hi'], 4)}, {g(hsp['a_hi'])} | {g(healthy['analysis']['envelope']['band_hz'][0] / 1e3)}–"
  f"{g(healthy['analysis']['envelope']['band_hz'][1] / 1e3)} | BPFO {g(hline['expected_hz'], 4)} | "
  f"{g(hline['hz'], 4)} | {hline['amplitude']:.2g} | {g(hline['ratio_to_median'])} | "
  f"{healthy['analysis']['verdict_label']} |")
w()
w(f"The healthy bearing's ball-passage line at BPFO is {hline['amplitude']:.2g} m²/s⁴, "
  f"{fault_line(summ[('outer', 'with', 'on')])[1]['amplitude'] / hline['amplitude']:.1e} times "
  "weaker than the reference dent's: its verdict only names the strongest of negligible lines "
  "(the varying compliance of the rolling balls), not a fault.")
w()
for race, _ in RACES:
    for env, envname in ENVS:
        n = f"{race}_env_{env}"
        s = summ[(race, "with", env)]
        name, line = fault_line(s)
        sp = spec[(race, "with", env)]
        w(f"### {race.capitalize()} race, {envname}")
        w()
        if env == "on":
            nn = f"{race}_no_shoulder_env_on"
            w("| with shoulder | without shoulder |")
            w("|---|---|")
            w(f"| {image(f'spectrum_{n}.png', 'spectrum with shoulder')} | {image(f'spectrum_{nn}.png', 'spectrum without shoulder')} |")
            w(f"| {image(f'envelope_{n}.png', 'envelope spectrum with shoulder')} | {image(f'envelope_{nn}.png', 'envelope spectrum without shoulder')} |")
        else:
            w("| amplitude spectrum | envelope spectrum |")
            w("|---|---|")
            w(f"| {image(f'spectrum_{n}.png', 'spectrum with shoulder')} | {image(f'envelope_{n}.png', 'envelope spectrum with shoulder')} |")
        w()
        s2 = summ[(race, "without", env)]
        _, line2 = fault_line(s2)
        sp2 = spec[(race, "without", env)]
        txt = (f"With shoulder the amplitude spectrum peaks at {g(sp['f_max'], 4)} Hz "
               f"({g(sp['a_max'])} m/s²) and its impulse lobes reach {g(sp['a_hi'])} m/s² at "
               f"{g(sp['f_hi'], 4)} Hz (without shoulder: {g(sp2['a_hi'])} m/s² at {g(sp2['f_hi'], 4)} Hz). "
               f"The envelope spectrum has its {name.upper()} line at {g(line['hz'], 4)} Hz "
               f"(expected {g(line['expected_hz'], 4)} Hz, resolution "
               f"{g(s['analysis']['envelope']['df_hz'])} Hz) with {g(line['amplitude'])} m²/s⁴, "
               f"{g(line['ratio_to_median'])} times the local median "
               f"(without shoulder: {g(line2['amplitude'])} m²/s⁴, ratio {g(line2['ratio_to_median'])}); "
               f"verdict: {s['analysis']['verdict_label']} (without shoulder: {s2['analysis']['verdict_label']}).")
        if race == "inner":
            sb = line.get("sidebands", [])
            if sb:
                txt += (" The BPFI line carries sidebands at ± the shaft frequency (the load-zone "
                        f"modulation), e.g. {g(sb[0]['hz'], 4)} Hz and {g(sb[1]['hz'], 4)} Hz.")
        son_ = summ[(race, "with", "on")]
        lon = fault_line(son_)[1]
        if env == "off" and line["amplitude"] < 0.2 * lon["amplitude"]:
            band = s["analysis"]["envelope"]["band_hz"]
            txt += (f" Although the point-contact signal is larger (RMS {g(s['stats']['ax']['rms'])} "
                    f"against {g(son_['stats']['ax']['rms'])} m/s²), its {name.upper()} line is "
                    f"{g(lon['amplitude'] / line['amplitude'], 2)} times weaker than the finite ball's: "
                    f"the signal is less impulsive (kurtosis {g(s['stats']['ax']['kurtosis'])} against "
                    f"{g(son_['stats']['ax']['kurtosis'])}; each passage is a long swing at the shaft's "
                    f"resonance, see the zoom in section 2), and the kurtogram settles on the narrow band "
                    f"{g(band[0] / 1e3)}–{g(band[1] / 1e3)} kHz, where little of it remains. The verdict is "
                    f"still right.")
        w(txt)
        w()

# ---------------------------------------------------------------- 4. sweeps
w("## 4. Effects of the dent's sizes")
w()
w("`dentsim sweep` of `examples/sweep_base.ini` (the reference dent, 0.25 s records), one "
  "key at a time, each with a second `--vary dent.ball_envelope=on,off`: in the trend plots "
  "the blue line is the finite ball (envelope on), the orange line point contact. The plots' "
  "axes are in SI units (m); the tables give µm or mm. Q_max is the largest ball contact "
  "force (healthy: {} N).".format(g(healthy["max_ball_force_N"])))
w()

SWEEPS = [
    ("depth", "dent.depth", "dent depth H_d", "µm", 1e6),
    ("diameter_no_shoulder", "dent.diameter", "dent diameter D_d (no shoulder)", "mm", 1e3),
    ("shoulder_height", "dent.shoulder_height", "shoulder height H_s", "µm", 1e6),
    ("shoulder_width", "dent.shoulder_width", "shoulder decay length ℓ_s", "µm", 1e6),
    ("shoulder_location", "dent.shoulder_location", "shoulder location s_s", "mm", 1e3),
]


def sweep_table(sp, key, label, unit, scale):
    w(f"| {label} ({unit}) | RMS on | RMS off | peak on | peak off | kurtosis on | kurtosis off | Q_max on (N) | Q_max off (N) |")
    w("|---|---|---|---|---|---|---|---|---|")
    for (x, ron), roff in zip(zip(*sp["on"]), sp["off"][1]):
        w(f"| {g(x * scale)} | {g(float(ron['rms']))} | {g(float(roff['rms']))} | {g(float(ron['peak']))} | "
          f"{g(float(roff['peak']))} | {g(float(ron['kurtosis']))} | {g(float(roff['kurtosis']))} | "
          f"{g(float(ron['max_ball_force']))} | {g(float(roff['max_ball_force']))} |")
    w()
    w("RMS and peak in m/s².")
    w()


def sweep_words(sp, unit, scale):
    parts = []
    for env, name in (("on", "With the envelope on"), ("off", "With point contact")):
        xs, rows = sp[env]
        parts.append(f"{name}, the peak {trend(xs, col(rows, 'peak'), unit, scale, 'm/s²')}; "
                     f"the RMS {trend(xs, col(rows, 'rms'), unit, scale, 'm/s²')}; "
                     f"the kurtosis {trend(xs, col(rows, 'kurtosis'), unit, scale, '')}.")
    return " ".join(parts).replace(" ;", ";").replace("  ", " ")


NOTES = {
    "depth": None,  # filled below
    "diameter_no_shoulder": ("Without shoulder the profile is the plain sine dent, so `shoulder_location` "
                             "(0.5 mm in `sweep_diameter_no_shoulder.ini`, to satisfy s_s ≥ D_d/2 up to "
                             "1 mm) has no effect. With the envelope on, a narrow dent is bridged (the "
                             "ball sinks by the chord drop only: {} µm at {} mm, {} µm at 0.3 mm), "
                             "a wide one is followed to its full depth; so the finite ball's response "
                             "grows steeply with the diameter, and from D_d = {} mm on its RMS is "
                             "within 10 % of the point contact's: both models then see the same "
                             "gentle sine."),
    "shoulder_height": None,
    "shoulder_width": ("ℓ_s is the decay length of the exponential shoulder (its flank slope at the "
                       "crest is H_s/ℓ_s): a smaller ℓ_s is a steeper, narrower rim."),
    "shoulder_location": ("s_s = 0.15 mm puts the crests on the dent's edge (D_d/2); moving them out "
                          "widens the span the ball has to bridge between the two crests."),
}

sec = 1
for name, key, label, unit, scale in SWEEPS:
    sp = split_env(read_results(os.path.join(WORK, "sweep", name, "results.csv")), key)
    w(f"### 4.{sec} {label[0].upper() + label[1:]}")
    sec += 1
    w()
    xs = sp["on"][0]
    w(f"{len(xs)} values from {g(xs[0] * scale)} to {g(xs[-1] * scale)} {unit}, the other sizes those of the reference dent.")
    if name == "diameter_no_shoulder":
        R = po["rolling_radius"]
        chord = [R - math.sqrt(R * R - a * a) for a in (xs[0] / 2, 0.15e-3)]
        ron, roff = col(sp["on"][1], "rms"), col(sp["off"][1], "rms")
        near = next((x for i, x in enumerate(xs)
                     if all(abs(ron[j] - roff[j]) <= 0.1 * roff[j] for j in range(i, len(xs)))), xs[-1])
        w(NOTES[name].format(um(chord[0]), mm(xs[0]), um(chord[1]), mm(near)))
    elif NOTES.get(name):
        w(NOTES[name])
    w()
    sweep_table(sp, key, label, unit, scale)
    w(f"| RMS | peak | kurtosis |")
    w("|---|---|---|")
    w(f"| {image(f'trend_{name}_rms.png', 'RMS')} | {image(f'trend_{name}_peak.png', 'peak')} | {image(f'trend_{name}_kurtosis.png', 'kurtosis')} |")
    w()
    words = sweep_words(sp, unit, scale)
    if name == "depth":
        xs, rows = sp["on"]
        pk = col(rows, "peak")
        rm = col(rows, "rms")
        i0 = next(i for i in range(len(xs)) if all(abs(q - pk[-1]) <= 1e-3 * pk[-1] for q in pk[i:])
                  and all(abs(q - rm[-1]) <= 1e-3 * rm[-1] for q in rm[i:]))
        w(f"**With the envelope on, deepening the dent beyond its chord drop changes nothing:** "
          f"from H_d = {um(xs[i0])} µm to {um(xs[-1])} µm the peak stays at {g(pk[-1])} m/s² and the "
          f"RMS at {g(rm[-1])} m/s² (within 0.1 %), because the ball's centre never sinks below "
          f"{um(po['deepest'])} µm: it rests on the shoulders' flanks at the dent's rims, and the dent's bottom is out of "
          f"its reach. Only the shallowest dents ({um(xs[0])}–{um(xs[max(i0 - 1, 0)])} µm), which the "
          f"ball does touch, respond: the peak rises from {g(pk[0])} to {g(pk[i0])} m/s². The point "
          f"contact instead follows the full depth: its peak and RMS grow with it. " + words)
    elif name == "shoulder_height":
        f_on = col(sp["on"][1], "max_ball_force")
        f_off = col(sp["off"][1], "max_ball_force")
        mono = all(np.diff(f_on) > 0) and all(np.diff(f_off) > 0)
        w(f"{'The largest ball contact force grows monotonically with the shoulder height' if mono else 'The largest ball contact force does not grow monotonically with the shoulder height'}: "
          f"from {g(f_on[0])} to {g(f_on[-1])} N with the envelope on and from {g(f_off[0])} to "
          f"{g(f_off[-1])} N with point contact (healthy {g(healthy['max_ball_force_N'])} N): the ball "
          f"is pressed harder on a higher rim. " + words)
        r_on = col(sp["on"][1], "rms")
        imin = int(np.argmin(r_on))
        if 0 < imin < len(r_on) - 1:
            w()
            w(f"With the finite ball the RMS is smallest ({g(r_on[imin])} m/s²) at "
              f"H_s = {um(sp['on'][0][imin])} µm, where the kurtosis is largest "
              f"({g(col(sp['on'][1], 'kurtosis')[imin])}): the signal is then a sharp, short pulse at each "
              f"passage and little else. A reading, not a measured decomposition: a low rim widens the "
              f"ball's smooth rise–fall–rise over the dent ({mm(po['disturbed_width'])} mm with 1 µm, "
              f"{mm(pon['disturbed_width'])} mm without shoulder), which excites the shaft's resonance "
              f"less than the bare dent's one-sided drop; a higher rim adds a larger excursion, and the "
              f"RMS grows again.")
        w()
        w(image("trend_shoulder_height_max_ball_force.png", "largest ball force against shoulder height"))
        w()
        w(f"*Largest ball force against shoulder height* (N against m): "
          f"{trend(sp['on'][0], f_on, 'µm', 1e6, 'N')} with the finite ball, "
          f"{trend(sp['off'][0], f_off, 'µm', 1e6, 'N')} with point contact.")
    else:
        w(words)
    w()

# Diameter with shoulder: ten sweeps of one diameter each.
w(f"### 4.{sec} Dent diameter with shoulder (s_s = D_d/2 + 0.02 mm)")
w()
w("The shoulder must stay outside the dent (s_s ≥ D_d/2), so here it moves with the rim: "
  "one two-case sweep (`--vary dent.ball_envelope=on,off`) per diameter, with "
  "`--set dent.diameter=D --set dent.shoulder_location=D/2+0.02mm`; the table joins them "
  "(no trend plot: each sweep has a single diameter).")
w()
base_dir = os.path.join(WORK, "sweep", "diameter_shoulder")
rows_all = []
for d in sorted(os.listdir(base_dir), key=lambda s: float(s[1:])):
    sj = load_json("sweep", "diameter_shoulder", d, "sweep.json")
    dd = sj["base"]["dents"][0]
    for r in read_results(os.path.join(base_dir, d, "results.csv")):
        r = dict(r)
        r["dent.diameter"] = dd["diameter_m"]
        r["s_s"] = dd["shoulder_location_m"]
        rows_all.append(r)
spd = split_env(rows_all, "dent.diameter")
sweep_table(spd, "dent.diameter", "dent diameter D_d", "mm", 1e3)
w(sweep_words(spd, "mm", 1e3))
w()
spn = split_env(read_results(os.path.join(WORK, "sweep", "diameter_no_shoulder", "results.csv")), "dent.diameter")
pk_s = col(spd["on"][1], "peak")
pk_n = col(spn["on"][1], "peak")
w(f"Compared with the dent without shoulder (section 4.2), the shoulder matters most for "
  f"narrow dents: at D_d = {mm(spd['on'][0][0])} mm the finite ball's peak is {g(pk_s[0])} m/s² "
  f"with shoulder and {g(pk_n[0])} m/s² without, at {mm(spd['on'][0][-1])} mm {g(pk_s[-1])} and "
  f"{g(pk_n[-1])} m/s².")
w()

# ------------------------------------------------- 5. line against round
def split_by(rows, key, by, values):
    """{value: (xs, rows)} of the rows with rows[by] == value, ordered by key."""
    out = {}
    for v in values:
        sel = sorted((r for r in rows if r[by] == v), key=lambda r: float(r[key]))
        out[v] = ([float(r[key]) for r in sel], sel)
    return out


def form_table(sp, label, unit, scale):
    w(f"| {label} ({unit}) | peak line | peak round | RMS line | RMS round | kurtosis line | "
      f"kurtosis round | Q_max line (N) | Q_max round (N) |")
    w("|---|---|---|---|---|---|---|---|---|")
    for (x, rl), rr in zip(zip(*sp["line"]), sp["round"][1]):
        w(f"| {g(x * scale)} | {g(float(rl['peak']))} | {g(float(rr['peak']))} | {g(float(rl['rms']))} | "
          f"{g(float(rr['rms']))} | {g(float(rl['kurtosis']))} | {g(float(rr['kurtosis']))} | "
          f"{g(float(rl['max_ball_force']))} | {g(float(rr['max_ball_force']))} |")
    w()
    w("RMS and peak in m/s².")
    w()


def holds_from(sp, metric, rel):
    """Smallest diameter from which on the round dent's metric is within rel
    of the line dent's (None: nowhere up to the largest)."""
    xs = sp["line"][0]
    a, b = col(sp["line"][1], metric), col(sp["round"][1], metric)
    for i in range(len(xs)):
        if all(abs(b[j] - a[j]) <= rel * abs(a[j]) for j in range(i, len(xs))):
            return xs[i]
    return None


cmap = load_json("contact_map.json")
a_static, b_static = cmap["hertz_semi_axes_static_m"]
w("## 5. Line or round: for which dent diameters does the line assumption hold?")
w()
w("The paper's model (and `dent.form = line`) makes the dent uniform across the track; a real "
  "dent is round (`dent.form = round`: the profile revolved about its centre). With "
  "`dent.contact = elastic` the elastic half-space solver carries the ball over either "
  "(docs/model.md §3.1, §6.1). The healthy contact ellipse at the largest static ball load is "
  f"{mm(2 * a_static)} mm wide across the track and {mm(2 * b_static)} mm long along it "
  "(`dentsim contact --map --json`): a round dent narrower than the width takes out only part of "
  "the ellipse, the rest still carries the ball, whereas a line dent takes out the whole width.")
w()
fns = split_by(read_results(os.path.join(WORK, "sweep", "form_no_shoulder", "results.csv")),
               "dent.diameter", "dent.form", ("line", "round"))
xs = fns["line"][0]
w(f"### 5.1 Without shoulder")
w()
w(f"One sweep over {len(xs)} diameters from {mm(xs[0])} to {mm(xs[-1])} mm × `dent.form = line, round` "
  "(`sweep_diameter_no_shoulder.ini`, H_s = 0, `--set dent.contact=elastic`).")
w()
form_table(fns, "dent diameter D_d", "mm", 1e3)
w(f"| peak | RMS | kurtosis | largest ball force |")
w("|---|---|---|---|")
w(f"| {image('trend_form_no_shoulder_peak.png', 'peak')} | {image('trend_form_no_shoulder_rms.png', 'RMS')} | "
  f"{image('trend_form_no_shoulder_kurtosis.png', 'kurtosis')} | "
  f"{image('trend_form_no_shoulder_max_ball_force.png', 'largest ball force')} |")
w()
rows_fs = []
base_dir = os.path.join(WORK, "sweep", "form_shoulder")
for d in sorted(os.listdir(base_dir), key=lambda s: float(s[1:])):
    sj = load_json("sweep", "form_shoulder", d, "sweep.json")
    dd = sj["base"]["dents"][0]
    for r in read_results(os.path.join(base_dir, d, "results.csv")):
        r = dict(r)
        r["dent.diameter"] = dd["diameter_m"]
        rows_fs.append(r)
fsh = split_by(rows_fs, "dent.diameter", "dent.form", ("line", "round"))
w("### 5.2 With shoulder (s_s = D_d/2 + 0.02 mm)")
w()
w("One two-case sweep (`--vary dent.form=line,round`) per diameter, the shoulder moving with "
  "the rim as in 4.6.")
w()
form_table(fsh, "dent diameter D_d", "mm", 1e3)


def verdict(sp, name):
    parts = []
    for metric, what in (("peak", "peak"), ("rms", "RMS"), ("max_ball_force", "largest ball force")):
        x = holds_from(sp, metric, 0.1)
        parts.append(f"the {what} from D_d = {mm(x)} mm on" if x is not None
                     else f"the {what} at none of the diameters")
    q_l, q_r = col(sp["line"][1], "max_ball_force"), col(sp["round"][1], "max_ball_force")
    i = 0
    return (f"{name}, the round dent's figures are within 10 % of the line dent's for " +
            ", ".join(parts) + f". At D_d = {mm(sp['line'][0][i])} mm the largest ball force is "
            f"{g(q_l[i])} N (line) against {g(q_r[i])} N (round); at {mm(sp['line'][0][-1])} mm "
            f"{g(q_l[-1])} N against {g(q_r[-1])} N (healthy {g(healthy['max_ball_force_N'])} N).")


w(verdict(fns, "Without shoulder") + " " + verdict(fsh, "With shoulder"))
w()
def ratios(sp, metric):
    return [float(r[metric]) / float(l[metric]) for l, r in zip(sp["line"][1], sp["round"][1])]


rn, rs = ratios(fns, "peak"), ratios(fsh, "peak")
xn, xsh = fns["line"][0], fsh["line"][0]
w(f"The round dent's peak is {g(100 * rn[0])} % of the line dent's at D_d = {mm(xn[0])} mm and "
  f"{g(100 * rn[-1])} % at {mm(xn[-1])} mm without shoulder (largest {g(100 * max(rn))} % at "
  f"{mm(xn[int(np.argmax(rn))])} mm), {g(100 * rs[0])} % and {g(100 * rs[-1])} % with shoulder "
  f"(largest {g(100 * max(rs))} % at {mm(xsh[int(np.argmax(rs))])} mm). Physically: a line dent "
  f"removes the support across the whole {mm(2 * a_static)} mm width of the ellipse, so the ball "
  "drops into it (or bridges it) as in the paper; a round dent of diameter D_d removes at most a "
  "D_d-wide strip of it, narrower still away from the dent's centre line, and the rest of the "
  "ellipse, on the undamaged race beside the dent, keeps carrying the load, so the force change "
  "and with it the acceleration are smaller. The gap closes only as D_d approaches and passes the "
  "contact width, and even then the crater's circular outline leaves the ellipse's ends supported "
  "over part of the passage: the line assumption overstates every dent narrower than the contact, "
  "most of all the small ones a debris particle leaves.")
w()
lo = read_results(os.path.join(WORK, "sweep", "lateral_offset", "results.csv"))
lo = sorted(lo, key=lambda r: float(r["dent.lateral_offset"]))
w("### 5.3 Round dent off the groove bottom")
w()
w("The default dent (0.3 mm, with shoulder) in round form, its centre moved across the track by "
  "`dent.lateral_offset`:")
w()
w("| lateral offset (mm) | peak (m/s²) | RMS (m/s²) | kurtosis | Q_max (N) |")
w("|---|---|---|---|---|")
for r in lo:
    w(f"| {mm(float(r['dent.lateral_offset']))} | {g(float(r['peak']))} | {g(float(r['rms']))} | "
      f"{g(float(r['kurtosis']))} | {g(float(r['max_ball_force']))} |")
w()
w(f"| peak | RMS | kurtosis | largest ball force |")
w("|---|---|---|---|")
w(f"| {image('trend_lateral_offset_peak.png', 'peak')} | {image('trend_lateral_offset_rms.png', 'RMS')} | "
  f"{image('trend_lateral_offset_kurtosis.png', 'kurtosis')} | "
  f"{image('trend_lateral_offset_max_ball_force.png', 'largest ball force')} |")
w()
pk = [float(r["peak"]) for r in lo]
qm = [float(r["max_ball_force"]) for r in lo]
rm = [float(r["rms"]) for r in lo]
i03 = int(np.argmin([abs(x - 0.3e-3) for x in fsh["line"][0]]))
w(f"Over offsets {mm(float(lo[0]['dent.lateral_offset']))}–{mm(float(lo[-1]['dent.lateral_offset']))} mm "
  f"the peak lies between {g(min(pk))} and {g(max(pk))} m/s², the RMS between {g(min(rm))} and "
  f"{g(max(rm))} m/s² and the largest ball force between {g(min(qm))} and {g(max(qm))} N, against "
  f"{g(float(fsh['line'][1][i03]['peak']))} m/s² and {g(float(fsh['line'][1][i03]['max_ball_force']))} N "
  f"for the same dent in line form (5.2): wherever the crater sits inside the ellipse (semi-axis "
  f"{mm(a_static)} mm across), it takes out only a small part of the support, so the offset moves "
  "the response by little next to the difference between the forms.")
w()

# ---------------------------------------------------------------- notes
w("## Notes and limits")
w()
w("- The figures are the program's PNG plots, copied unchanged; SVG versions are written "
  "by the same commands (`dentsim run` with `--set output.plot_format=svg` or `both`; "
  "`dentsim profile` and the sweep's trend plots always), not kept here, to keep the "
  "repository small.")
w("- Sweep cases are 0.25 s records (about 27 outer-race dent passages, but only about 7 "
  "loaded passages of an inner-race dent); their envelope-spectrum resolution is 4 Hz.")
w("- The metrics are those of the shaft acceleration a_x of the 2-DOF model, with no "
  "transfer path to a housing sensor and no noise; their absolute levels depend on the "
  "model's mass and damping (section 'Reference case').")
w("- Regenerate with `examples/study.sh build/dentsim` (about "
  f"{SECONDS if SECONDS is not None else 'a few'} s of simulation).")
print("\n".join(out))

#!/usr/bin/python3
"""marginal.py -- CPU per simulated second against duration (issue 12, 1).

`dentsim run --set simulation.duration=D --set output.plots=off -o NEW` for
each D, the durations interleaved round after round so that a drift of the
machine's speed reaches all of them alike; each run writes into a directory
that does not exist yet (removed after the run, outside the timed process).
CPU is user + system time of the finished process from the kernel's
accounting (os.wait4, microseconds; GNU time prints 10 ms).  Reported per D:
the median CPU, the marginal CPU per simulated second
(CPU(D) - CPU(0.01 s)) / D and its ratio to the longest duration's.  With
--baseline OTHER the same runs of OTHER alternate with them, and the
median of the pairs' ratios is printed for each D.

    /usr/bin/python3 bench/marginal.py [--dentsim build/dentsim]
        [--baseline OLD] [--durations 1,10,20,100] [--rounds 7]
        [--long-rounds 3] [--longest-rounds 1]

Durations of 100 s and more run in --long-rounds of the rounds only (a
100 s run takes about 3.5 s of CPU), of 1000 s and more in --longest-rounds
(about 35 s of CPU and a 3.3 GB signal.csv in the temporary directory).
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile


def cpu_of(prog, duration, work):
    """CPU seconds (user + system) of one run into a fresh directory."""
    out = tempfile.mkdtemp(dir=work)
    os.rmdir(out)  # the run creates it, as a user's new case does
    args = [prog, "run", "--set", "simulation.duration=%s s" % duration,
            "--set", "output.plots=off", "-o", out]
    with open(os.devnull, "wb") as null:
        p = subprocess.Popen(args, stdout=null, stderr=null)
        _, status, ru = os.wait4(p.pid, 0)
    shutil.rmtree(out, ignore_errors=True)
    if status != 0:
        sys.exit("marginal.py: %s failed (status %d)" % (" ".join(args), status))
    return ru.ru_utime + ru.ru_stime


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--dentsim", default=os.path.join(here, "..", "build", "dentsim"))
    ap.add_argument("--baseline", default=None)
    ap.add_argument("--durations", default="1,10,20,100")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--long-rounds", type=int, default=3)
    ap.add_argument("--longest-rounds", type=int, default=1)
    a = ap.parse_args()
    durs = [0.01] + [float(d) for d in a.durations.split(",")]
    progs = [a.dentsim] + ([a.baseline] if a.baseline else [])
    cpu = {(p, d): [] for p in progs for d in durs}
    pairs = {d: [] for d in durs}
    work = tempfile.mkdtemp(prefix="dentsim-marginal.")
    try:
        for r in range(a.rounds):
            for d in durs:
                if (d >= 100 and r >= a.long_rounds) or (d >= 1000 and r >= a.longest_rounds):
                    continue
                got = [cpu_of(p, d, work) for p in progs]
                for p, c in zip(progs, got):
                    cpu[(p, d)].append(c)
                if len(got) == 2:
                    pairs[d].append(got[0] / got[1])
    finally:
        shutil.rmtree(work, ignore_errors=True)
    longest = durs[-1]
    for p in progs:
        med = {d: statistics.median(cpu[(p, d)]) for d in durs}
        marg = {d: (med[d] - med[0.01]) / d for d in durs[1:]}
        print("\n%s\n" % p)
        print("| duration | runs | CPU, median (ms) | marginal (ms per simulated s) "
              "| marginal / %g s's |" % longest)
        print("|---:|---:|---:|---:|---:|")
        for d in durs:
            m = "" if d == 0.01 else "%.2f | %.3f" % (1e3 * marg[d], marg[d] / marg[longest])
            print("| %g s | %d | %.1f | %s |" % (d, len(cpu[(p, d)]), 1e3 * med[d],
                                               m if m else " | "))
    if a.baseline:
        print("\npaired ratios, %s / %s (median, min-max):\n" % (progs[0], progs[1]))
        for d in durs:
            v = pairs[d]
            print("- %g s: %.3f (%.3f-%.3f), %d pairs" % (d, statistics.median(v), min(v),
                                                          max(v), len(v)))


if __name__ == "__main__":
    main()

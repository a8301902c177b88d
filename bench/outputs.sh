#!/bin/sh
# bench/outputs.sh — what the outputs of a run cost: the default 1 s run
# with output.format = csv, hdf5 and both (figures off), and with its
# figures against the same run without them.
#
# Each configuration runs REPEAT times (default 7), the configurations in
# turn (A B C A B C ...) so that a drift of the shared machine's speed hits
# them alike; the CPU time of each run (user + system, the child's rusage)
# is taken and the median reported, with the ratios of the medians:
#   hdf5 / csv     a run writing signal.h5 against one writing signal.csv
#   both - hdf5    the CSV's own cost; both - csv: the HDF5 file's own cost
#   figures        the default run (figures on) against figures off
# and, paired, the median over the rounds of each round's own figure (its
# runs are neighbours in time, so a drift of the machine's speed cancels):
# both - hdf5, both - csv, their difference, and figures / csv.  The minor
# page faults of each configuration (the child's rusage; they do not vary
# from run to run) are printed beside its CPU time.
# Environment: DENTSIM (default build/dentsim), PYTHON (default
# /usr/bin/python3), REPEAT, DURATION (default 1s), KEEP=1 keeps the work
# directory.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
cd "$root"
DENTSIM=${DENTSIM:-build/dentsim}
PYTHON=${PYTHON:-/usr/bin/python3}
REPEAT=${REPEAT:-7}
DURATION=${DURATION:-1s}
work=$(mktemp -d "${TMPDIR:-/tmp}/dentsim-outputs.XXXXXX")
if [ "${KEEP:-0}" = 1 ]; then echo "work directory: $work" >&2; else trap 'rm -rf "$work"' EXIT; fi
exec "$PYTHON" - "$DENTSIM" "$work" "$REPEAT" "$DURATION" <<'PY'
import os, resource, statistics, subprocess, sys
dentsim, work, repeat, duration = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
base = ["run", "--force", "--set", "simulation.duration=" + duration]
configs = {
    "csv": ["--set", "output.plots=off", "--set", "output.format=csv"],
    "hdf5": ["--set", "output.plots=off", "--set", "output.format=hdf5"],
    "both": ["--set", "output.plots=off", "--set", "output.format=both"],
    "figures": [],
}
cpu = {k: [] for k in configs}
faults = {k: [] for k in configs}
for r in range(repeat + 1):           # the first round warms the caches, not counted
    for k, extra in configs.items():
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run([dentsim] + base + ["-o", os.path.join(work, k)] + extra,
                       check=True, stdout=subprocess.DEVNULL)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if r:
            cpu[k].append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
            faults[k].append(after.ru_minflt - before.ru_minflt)
med = {k: statistics.median(v) for k, v in cpu.items()}
flt = {k: statistics.median(v) for k, v in faults.items()}
for k in configs:
    print("%-8s cpu median %.3f s  (min %.3f, max %.3f, %d runs)  %d page faults"
          % (k, med[k], min(cpu[k]), max(cpu[k]), repeat, flt[k]))
size = lambda k, f: os.path.getsize(os.path.join(work, k, f))
print("signal.csv %.2f MB, signal.h5 %.2f MB" % (size("csv", "signal.csv") / 1e6, size("hdf5", "signal.h5") / 1e6))
print("hdf5 / csv run          %.3f" % (med["hdf5"] / med["csv"]))
print("CSV's own cost          %.1f ms (both - hdf5)" % (1e3 * (med["both"] - med["hdf5"])))
print("HDF5 file's own cost    %.1f ms (both - csv)" % (1e3 * (med["both"] - med["csv"])))
print("figures on / off        %.3f" % (med["figures"] / med["csv"]))
pair = lambda f: statistics.median([f(r) for r in range(repeat)])
csv_own = pair(lambda r: cpu["both"][r] - cpu["hdf5"][r])
h5_own = pair(lambda r: cpu["both"][r] - cpu["csv"][r])
print("paired, median of the rounds':")
print("  CSV's own cost        %.1f ms, %d page faults" % (1e3 * csv_own, flt["both"] - flt["hdf5"]))
print("  HDF5 file's own cost  %.1f ms, %d page faults" % (1e3 * h5_own, flt["both"] - flt["csv"]))
print("  HDF5's own - CSV's    %.1f ms (= hdf5 - csv run)" % (1e3 * pair(lambda r: cpu["hdf5"][r] - cpu["csv"][r])))
print("  figures on / off      %.3f" % pair(lambda r: cpu["figures"][r] / cpu["csv"][r]))
PY

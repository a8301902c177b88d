#!/bin/bash
# memory.sh — peak memory and CPU of long records (issue 12, section 1):
#  1. `dentsim run --set simulation.duration=D --set output.plots=off` for
#     D in DURATIONS: peak RSS (GNU time's %M) and CPU (user + sys) per
#     simulated second, whole process, the median of REPEAT runs (one run
#     for D >= 100 s); also the CPU of a 0.01 s run (start-up, model,
#     settling: the fixed cost) and the marginal CPU per simulated second
#     (CPU(D) - CPU(0.01 s)) / D.
#  2. `dentsim analyze` of a 10-minute, 7.2 M-sample CSV recording written
#     by bench/long_recording.py (170 MB, generated into the work directory,
#     never committed).
# With BASELINE=/path/to/an/older/dentsim the same commands run with it
# (durations BASELINE_DURATIONS, default 1 10 100).  Results: a Markdown table on stdout (bench/README.md).
#
#   DENTSIM=build/dentsim DURATIONS="1 10 100 1000" REPEAT=3 bench/memory.sh
# The 1000 s run writes a 3.3 GB signal.csv into the work directory (removed
# at the end) and takes about 40 s of CPU.
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
DENTSIM=${DENTSIM:-$HERE/../build/dentsim}
BASELINE=${BASELINE:-}
DURATIONS=${DURATIONS:-"1 10 100 1000"}
BASELINE_DURATIONS=${BASELINE_DURATIONS:-"1 10 100"} # the old whole-record analysis needs 4 GB at 1000 s
REPEAT=${REPEAT:-3}
PYTHON=${PYTHON:-/usr/bin/python3}
ANALYZE=${ANALYZE:-1}
W=$(mktemp -d "${TMPDIR:-/tmp}/dentsim-memory.XXXXXX")
trap 'rm -rf "$W"' EXIT

# measure PROGRAM ARGS...: "peak_KiB cpu_s" of one run (GNU time).  The
# previous run's output is removed first, outside the timed process: with
# --force the run itself would delete it, and unlinking a just-written
# signal.csv's dirty pages costs the process per simulated second of the
# previous run (6 % of a 10 s run's CPU samples; bench/README.md, "Page
# faults").
measure() {
  rm -rf "$W/run" "$W/run".*
  /usr/bin/time -f "%M %U %S" -o "$W/time" "$@" >/dev/null 2>"$W/stderr" \
    || { echo "failed: $* ($(tail -1 "$W/stderr"))" >&2; echo "nan nan"; return; }
  awk '{printf "%s %.3f\n", $1, $2 + $3}' "$W/time"
}

# median_of N PROGRAM ARGS...: the median peak and the median CPU of N runs.
median_of() {
  local n=$1; shift
  for _ in $(seq "$n"); do measure "$@"; done > "$W/runs"
  local p c
  p=$(cut -d' ' -f1 "$W/runs" | sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}')
  c=$(cut -d' ' -f2 "$W/runs" | sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}')
  echo "$p $c"
}

table() { # PROGRAM LABEL DURATIONS
  local prog=$1 label=$2 durations=$3
  read -r p0 c0 < <(median_of "$REPEAT" "$prog" run --set "simulation.duration=0.01 s" \
                      --set output.plots=off -o "$W/run")
  echo
  echo "### $label: \`dentsim run --set simulation.duration=D --set output.plots=off\`"
  echo
  echo "fixed cost (0.01 s run): ${c0} s of CPU, $((p0 / 1024)) MiB"
  echo
  echo "| duration | peak RSS (MiB) | CPU (s) | CPU per simulated s (s) | marginal CPU per simulated s (s) |"
  echo "|---:|---:|---:|---:|---:|"
  for d in $durations; do
    local r=$REPEAT
    awk -v d="$d" 'BEGIN {exit !(d >= 100)}' && r=1
    read -r p c < <(median_of "$r" "$prog" run --set "simulation.duration=$d s" \
                      --set output.plots=off -o "$W/run")
    awk -v d="$d" -v p="$p" -v c="$c" -v c0="$c0" 'BEGIN {
      printf "| %g s | %.1f | %.2f | %.4f | %.4f |\n", d, p / 1024, c, c / d, (c - c0) / d }'
  done
}

table "$DENTSIM" "dentsim ($DENTSIM)" "$DURATIONS"
[ -n "$BASELINE" ] && table "$BASELINE" "baseline ($BASELINE)" "$BASELINE_DURATIONS"

if [ "$ANALYZE" = 1 ]; then
  "$PYTHON" "$HERE/long_recording.py" "$W/long.csv" 600 12000
  echo
  echo "### \`dentsim analyze\` of a 600 s, 7.2 M-sample CSV recording (12 kHz)"
  echo
  echo "| program | peak RSS (MiB) | CPU (s) |"
  echo "|---|---:|---:|"
  for prog in "$DENTSIM" $BASELINE; do
    read -r p c < <(median_of 1 "$prog" analyze "$W/long.csv" --rpm 1797 --json)
    awk -v p="$p" -v c="$c" -v n="$prog" 'BEGIN {printf "| %s | %.1f | %.2f |\n", n, p / 1024, c}'
  done
fi

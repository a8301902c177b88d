#!/bin/bash
# test_diagnosis_sim.sh — detection and diagnosis of simulated records
# (issue 14): the healthy bearing (examples/healthy.ini: varying compliance
# only, a real BPFO line but no impacts) with slip 1 % and measurement noise
# at 40, 30, 20, 10 and 0 dB SNR, two seeds each, must be called healthy
# with the verdict none (at 30 dB and above its load-zone jerks are
# impulsive in a band of about 0.1 % of the power, below the kurtogram's
# 1 % floor, docs/model.md section 10); the outer- and inner-race dents (examples/dent_outer.ini,
# dent_inner.ini) with slip and noise at 20 and 0 dB must be called damaged
# and named outer race / inner race, and so must a small outer-race dent
# (0.05 mm, 0.2 um deep) at 40 dB, whose impacts the floor must not hide.
# The oracle is the simulation's own
# configuration: which race carries the dent, or none.
source "$DS_SOURCE_DIR/tests/lib.sh"
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
EX="$DS_SOURCE_DIR/examples"

# diagnose INI SNR SEED [--set ...]: run it and print "state component verdict".
diagnose() {
  local ini=$1 snr=$2 seed=$3; shift 3
  "$DENTSIM" run "$EX/$ini" -o "$W/r" --force --set "simulation.noise_snr=$snr dB" \
    --set simulation.slip=0.01 --set "simulation.seed=$seed" --set output.plots=off "$@" \
    >/dev/null 2>"$W/err" || { echo "run-failed $(cat "$W/err")"; return; }
  "$DENTSIM" analyze "$W/r" --json --no-plots >"$W/a.json" 2>"$W/err" \
    || { echo "analyze-failed $(cat "$W/err")"; return; }
  json_get "$W/a.json" "j['detection']['state'] + '|' + j['diagnosis']['component'] + '|' + j['verdict']"
}

for snr in 40 30 20 10 0; do
  for seed in 1 2; do
    got=$(diagnose healthy.ini $snr $seed)
    [ "$got" = "healthy|none|none" ] && ok "healthy, slip 1 %, SNR $snr dB, seed $seed: healthy" \
      || fail "healthy, slip 1 %, SNR $snr dB, seed $seed: got $got"
  done
done
for snr in 20 0; do
  got=$(diagnose dent_outer.ini $snr 1)
  [ "$got" = "damaged|outer race|bpfo" ] && ok "outer-race dent, SNR $snr dB: damaged, outer race" \
    || fail "outer-race dent, SNR $snr dB: got $got"
  got=$(diagnose dent_inner.ini $snr 1)
  [ "$got" = "damaged|inner race|bpfi" ] && ok "inner-race dent, SNR $snr dB: damaged, inner race" \
    || fail "inner-race dent, SNR $snr dB: got $got"
done
got=$(diagnose dent_outer.ini 40 1 --set dent.diameter=0.05mm --set dent.depth=0.2um \
  --set dent.shoulder_height=0um)
[ "$got" = "damaged|outer race|bpfo" ] && ok "small outer-race dent, SNR 40 dB: damaged, outer race" \
  || fail "small outer-race dent (0.05 mm, 0.2 um), SNR 40 dB: got $got"

finish

# lib_fit.sh — the check of a simulated dent sized by dentsim fit, shared by
# tests/test_fit.sh and tests/test_fit_estimates.sh (two scripts so that ctest
# runs their fits side by side).  Source it after lib.sh with $W set.

# sized NAME D_MM RACE MODEL KHZ SLIP SNR [RUN ARGS...]: simulate DURATION
# (default 1 s), fit, check the diameter within TOL (default 0.10, 10 %) and,
# unless INTERVAL=no, the interval holding it; with AVERAGING set, the fit's
# averaging of the passages (its JSON word `averaging`) equal to it
sized() {
  local name=$1 d=$2 race=$3 model=$4 khz=$5 slip=$6 snr=$7; shift 7
  local loc
  loc=$("$PYTHON" -c "print('%gmm' % ($d / 2 + 0.02))")
  "$DENTSIM" run --no-plots -o "$W/$name" --set "dent.diameter=${d}mm" --set "dent.race=$race" \
    --set "model.type=$model" --set "simulation.sample_rate=${khz}kHz" --set "simulation.slip=$slip" \
    --set "simulation.noise_snr=$snr" --set "simulation.duration=${DURATION:-1s}" \
    --set "dent.shoulder_location=$loc" "$@" >/dev/null 2>"$W/err" \
    || { fail "$name: dentsim run failed: $(cat "$W/err")"; return; }
  if ! "$DENTSIM" fit "$W/$name" --race "$race" --set "model.type=$model" $FITARGS --json \
       > "$W/$name.json" 2>"$W/err"; then
    fail "$name: dentsim fit failed: $(cat "$W/err")"; return
  fi
  local got lo hi
  got=$(json_get "$W/$name.json" "j['diameter_m']")
  lo=$(json_get "$W/$name.json" "j['diameter_interval_m'][0]")
  hi=$(json_get "$W/$name.json" "j['diameter_interval_m'][1]")
  local tol=${TOL:-0.10}
  close "$got" "${d}e-3" "$tol" && ok "$name: diameter $got m within $tol of ${d} mm" \
    || fail "$name: diameter $got m, want ${d} mm within $tol"
  if [ -n "$AVERAGING" ]; then
    local avg
    avg=$(json_get "$W/$name.json" "j['averaging']")
    [ "$avg" = "$AVERAGING" ] && ok "$name: passages $avg" \
      || fail "$name: passages $avg, want $AVERAGING"
  fi
  [ "$INTERVAL" = no ] && return
  "$PYTHON" -c "import sys; lo,hi,t=map(float,sys.argv[1:]); sys.exit(0 if lo<=t<=hi else 1)" \
    "$lo" "$hi" "${d}e-3" && ok "$name: interval [$lo, $hi] m holds ${d} mm" \
    || fail "$name: interval [$lo, $hi] m misses ${d} mm"
  if [ -n "$SHOULDER_UM" ]; then
    # the shoulder height estimated (the oracle: the dent.shoulder_height simulated)
    json_get "$W/$name.json" "1 if j['shoulder_height_source'] in ('estimated', 'prior kept') and j['shoulder_height_interval_m'][0] <= $SHOULDER_UM * 1e-6 <= j['shoulder_height_interval_m'][1] else 0" \
      | grep -qx 1 && ok "$name: shoulder interval $(json_get "$W/$name.json" "j['shoulder_height_interval_m']") m holds $SHOULDER_UM um" \
      || fail "$name: shoulder $(json_get "$W/$name.json" "(j.get('shoulder_height_m'), j.get('shoulder_height_source'), j.get('shoulder_height_interval_m'))") misses $SHOULDER_UM um"
  fi
  [ -z "$DEPTH_UM" ] && return
  # the depth estimated (the oracle: the dent.depth simulated), its interval holding it
  json_get "$W/$name.json" "1 if j['depth_interval_m'][0] <= $DEPTH_UM * 1e-6 <= j['depth_interval_m'][1] and (j['depth_is_lower_bound'] or j['depth_interval_m'][1] < 5 * j['depth_interval_m'][0]) else 0" \
    | grep -qx 1 && ok "$name: depth interval $(json_get "$W/$name.json" "j['depth_interval_m']") m holds $DEPTH_UM um" \
    || fail "$name: depth $(json_get "$W/$name.json" "(j.get('depth_m'), j.get('depth_interval_m'))") misses $DEPTH_UM um (or spans over 5x)"
}

# test_fit.sh — dentsim fit sizes dents of known diameter (the oracle: the
# dent.diameter the recording was simulated with): within 10 % and inside
# the interval, on both races, 2-DOF and 5-DOF, 12 and 48 kHz, with slip
# and noise (the full grid is examples/fit_validation.py's, docs/validation.md);
# bad options and short records exit 2 naming what is wrong.
. "$DS_SOURCE_DIR/tests/lib.sh"
W=$(mktemp -d "${TMPDIR:-/tmp}/ds_fit.XXXXXX")
trap 'rm -rf "$W"' EXIT

# sized NAME D_MM RACE MODEL KHZ SLIP SNR [RUN ARGS...]: simulate 1 s, fit, check
# the diameter within 10 % and, unless INTERVAL=no, the interval holding it
sized() {
  local name=$1 d=$2 race=$3 model=$4 khz=$5 slip=$6 snr=$7; shift 7
  local loc
  loc=$("$PYTHON" -c "print('%gmm' % ($d / 2 + 0.02))")
  "$DENTSIM" run --no-plots -o "$W/$name" --set "dent.diameter=${d}mm" --set "dent.race=$race" \
    --set "model.type=$model" --set "simulation.sample_rate=${khz}kHz" --set "simulation.slip=$slip" \
    --set "simulation.noise_snr=$snr" --set "simulation.duration=1s" \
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
  close "$got" "${d}e-3" 0.10 && ok "$name: diameter $got m within 10 % of ${d} mm" \
    || fail "$name: diameter $got m, want ${d} mm within 10 %"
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

FITARGS= INTERVAL=yes
# with 1 % slip at 48 kHz the diameter comes out 2 % long (1.021 mm) beyond
# the bootstrap's percentiles (the slip's ringing from the neighbouring
# passages, which the model without slip does not average away); the
# interval is scaled by sqrt(S / noise) where the residual exceeds the
# passages' noise (docs/model.md §14.4): 1.000-1.042 mm, the check restored
sized outer_2dof_48k_1mm_slip_20dB 1 outer 2dof 48 0.01 20dB
sized inner_5dof_12k_2mm 2 inner 5dof 12 0 off
sized outer_2dof_48k_0.2mm 0.2 outer 2dof 48 0 off
# the failure classes of the passages' alignment (docs/model.md §14.1),
# each of which the best-lag alignment with the bands from 0 Hz failed:
# at 0 dB, aligned onto noise (0.977 mm, interval 0.946-0.995 mm);
sized outer_2dof_48k_1mm_slip_0dB 1 outer 2dof 48 0.01 0dB
# the inner race with slip on the 2-DOF model, passages out of the load
# zone aligned onto noise (1.911 mm, 1.640-1.984; 0.946 mm, 0.883-0.975);
sized inner_2dof_12k_2mm_slip_20dB 2 inner 2dof 12 0.01 20dB
sized inner_2dof_48k_1mm_slip_20dB 1 inner 2dof 48 0.01 20dB
# the 5-DOF slow modes below fs/32, which slip smears (1.055 mm, 1.037-1.073)
sized outer_5dof_48k_1mm_slip_20dB 1 outer 5dof 48 0.01 20dB
# at 0 dB the lags' posteriors spread the recording's passages, which the
# model's are not: sized 1.119 mm (interval 0.228-1.242) until the model's
# average was smeared by the recording's lag kernel (docs/model.md §14.3)
sized outer_5dof_12k_1mm_slip_0dB 1 outer 5dof 12 0.01 0dB
# dents deeper and shallower than the default 5 um, the depth left to the
# fit (docs/model.md §14.5): with the depth assumed at 5 um the 20 um dent
# was sized 0.889 mm (0.847-0.923) and the 2 um one 1.064 mm (1.045-1.082,
# noiseless); 20 um is below the reach of the ball into a 1 mm dent (about
# 31 um for a flat bottom, less for the sine), so deeper looks alike
DEPTH_UM=20 sized outer_2dof_48k_1mm_depth20_20dB 1 outer 2dof 48 0 20dB --set dent.depth=20um
DEPTH_UM=2 sized outer_2dof_48k_1mm_depth2 1 outer 2dof 48 0 off --set dent.depth=2um
# shoulders other than the default 1 um, the height left to the fit
# (docs/model.md §14.6): none, and 3 um, which with the shoulder assumed
# at 1 um the depth stage took for a 10.8 um depth (a 4 um shoulder at
# 12 kHz: 1.164 mm, 1.089-1.237, the truth outside)
SHOULDER_UM=0 sized outer_2dof_12k_1mm_shoulder0 1 outer 2dof 12 0 off --set dent.shoulder_height=0um
SHOULDER_UM=3 sized outer_2dof_12k_1mm_shoulder3 1 outer 2dof 12 0 off --set dent.shoulder_height=3um
# --set dent.shoulder_height fixes it: assumed, not estimated (any form)
for set in "dent.shoulder_height=1um" "dent1.shoulder_height=1um" " dent1 . shoulder_height = 1 um"; do
  "$DENTSIM" fit "$W/outer_2dof_12k_1mm_shoulder3" --race outer --set "$set" --json > "$W/sh_given.json" 2>"$W/err" \
    && [ "$(json_get "$W/sh_given.json" "(j.get('assumed_shoulder_height_m'), j.get('shoulder_height_source'), 'shoulder_height_interval_m' in j)")" = "(1e-06, 'given', False)" ] \
    && ok "--set '$set': the shoulder assumed (assumed_shoulder_height_m 1e-06, source given)" \
    || fail "--set '$set': $(cat "$W/err") $(json_get "$W/sh_given.json" "(j.get('assumed_shoulder_height_m'), j.get('shoulder_height_source'))")"
done
# the method names the grids searched: the depth's, not the shoulder's given
json_get "$W/sh_given.json" "j['method']" | grep -q 'at each depth of a grid' \
  && ok "shoulder given: the method names the depth's grid only" \
  || fail "shoulder given: method '$(json_get "$W/sh_given.json" "j['method']")'"
# a passage of 1.4 samples does not resolve the depth (a wider, shallower
# dent looks alike: 0.438 mm when it was estimated): assumed, and said so
"$DENTSIM" run --no-plots -o "$W/small12" --set dent.diameter=0.2mm --set dent.race=inner \
  --set model.type=5dof --set simulation.sample_rate=12kHz --set simulation.duration=1s \
  --set dent.shoulder_location=0.12mm >/dev/null 2>&1
"$DENTSIM" fit "$W/small12" --race inner --json > "$W/inner_5dof_12k_0.2mm.json" 2>"$W/err"
json_get "$W/inner_5dof_12k_0.2mm.json" "1 if j['depth_source'] == 'too few samples' and j['shoulder_height_source'] == 'too few samples' and j['passage_samples'] < 4 and 'depth_interval_m' not in j and 'shoulder_height_interval_m' not in j else 0" \
  | grep -qx 1 && ok "0.2 mm at 12 kHz (1.4 samples): the depth and shoulder assumed, their source says why" \
  || fail "0.2 mm at 12 kHz: $(json_get "$W/inner_5dof_12k_0.2mm.json" "(j.get('depth_source'), j.get('passage_samples'))")"
# --set dent.depth fixes the depth: assumed, not estimated
# in any form the configuration takes (dent1 is the first dent; spaces)
for set in "dent.depth=5um" "dent1.depth=5um" " dent . depth = 5 um"; do
  "$DENTSIM" fit "$W/outer_2dof_48k_1mm_depth2" --race outer --set "$set" --json > "$W/assumed.json" 2>"$W/err" \
    && [ "$(json_get "$W/assumed.json" "(j.get('assumed_depth_m'), j.get('depth_source'))")" = "(5e-06, 'given')" ] \
    && ok "--set '$set': the depth assumed (assumed_depth_m 5e-06, depth_source given)" \
    || fail "--set '$set': $(cat "$W/err") $(json_get "$W/assumed.json" "(j.get('assumed_depth_m'), j.get('depth_source'))")"
done
json_get "$W/assumed.json" "j['method']" | grep -q 'at each shoulder height of a grid' \
  && ok "depth given: the method names the shoulder's grid only" \
  || fail "depth given: method '$(json_get "$W/assumed.json" "j['method']")'"
FITARGS="--shape rectangular" INTERVAL=yes
sized rectangular_outer_5dof_48k_0.5mm 0.5 outer 5dof 48 0 off --set dent.shape=rectangular
[ "$(json_get "$W/rectangular_outer_5dof_48k_0.5mm.json" "j.get('shoulder_height_source')")" = "no shoulder" ] \
  && ok "rectangular: no shoulder estimated (shoulder_height_source 'no shoulder')" \
  || fail "rectangular: shoulder_height_source $(json_get "$W/rectangular_outer_5dof_48k_0.5mm.json" "j.get('shoulder_height_source')")"

J="$W/outer_2dof_48k_1mm_slip_20dB.json"
keys=$(json_get "$J" "' '.join(k for k in ('diameter_m','diameter_interval_m','race','method') if k in j)")
[ "$keys" = "diameter_m diameter_interval_m race method" ] && ok "JSON has diameter_m, diameter_interval_m, race, method" \
  || fail "JSON keys: $keys"
[ "$(json_get "$J" "j['race']")" = outer ] && ok "JSON race: outer" || fail "JSON race: $(json_get "$J" "j['race']")"
# the text report says it in one sentence first
first=$("$DENTSIM" fit "$W/outer_2dof_48k_1mm_slip_20dB" --race outer | sed -n 3p)
printf '%s' "$first" | grep -qE '^  Outer-race defect [0-9.]+ mm long along the rolling direction \(' \
  && ok "text report opens with the sentence ($first)" || fail "text report's first line: '$first'"
# without --race the diagnosis names the race
"$DENTSIM" fit "$W/inner_5dof_12k_2mm" --set model.type=5dof --json > "$W/auto.json" 2>"$W/err" \
  && [ "$(json_get "$W/auto.json" "j['race']")" = inner ] && ok "no --race: the analysis's diagnosis, inner" \
  || fail "no --race: $(cat "$W/err")"

# a run directory's summary.json gives the model its bearing and model.type
# (the recording's 5-DOF, no --set); --set still overrides it
"$DENTSIM" fit "$W/inner_5dof_12k_2mm" --race inner --json > "$W/own.json" 2>"$W/err" \
  && [ "$(json_get "$W/own.json" "j['model']")" = 5dof ] && ok "run directory: its model.type (5dof) is the model's" \
  || fail "run directory's model.type: $(cat "$W/err") $(json_get "$W/own.json" "j.get('model')")"
"$DENTSIM" run --no-plots -o "$W/fan" --set bearing.balls=8 --set bearing.ball_diameter=6.746mm \
  --set bearing.pitch_diameter=28.5mm --set simulation.duration=1s >/dev/null 2>&1
"$DENTSIM" fit "$W/fan" --race outer --json > "$W/fan.json" 2>"$W/err" \
  && json_get "$W/fan.json" "j['nominal_period_s']" > "$W/t0" \
  && close "$(cat "$W/t0")" "$("$PYTHON" -c "
import math; Z, d, D, rpm = 8, 6.746, 28.5, 1797
print(1 / (Z / 2 * rpm / 60 * (1 - d / D)))")" 1e-9 \
  && ok "run directory: its bearing (6203, 8 balls) sets the fault period $(cat "$W/t0") s" \
  || fail "run directory's bearing: $(cat "$W/err") period $(cat "$W/t0" 2>/dev/null)"
# a run directory recorded on ay: the model is read on ay too (the oracle for
# the size: the summary's dent.diameter), unless --channel names another column
"$DENTSIM" run --no-plots -o "$W/ay" --set output.channel=ay --set simulation.duration=1s >/dev/null 2>&1
"$DENTSIM" fit "$W/ay" --race outer --json > "$W/ay.json" 2>"$W/err" \
  && [ "$(json_get "$W/ay.json" "j['channel']")" = ay ] \
  && close "$(json_get "$W/ay.json" "j['diameter_m']")" \
       "$(json_get "$W/ay/summary.json" "j['config']['dents'][0]['diameter_m']")" 0.10 \
  && ok "run directory on ay: modelled on ay, diameter within 10 % of its dent's" \
  || fail "run directory on ay: $(cat "$W/err") $(json_get "$W/ay.json" "(j.get('channel'), j.get('diameter_m'))")"
"$DENTSIM" fit "$W/ay" --race outer --channel ax --json > "$W/ax.json" 2>"$W/err" \
  && [ "$(json_get "$W/ax.json" "j['channel']")" = ax ] && ok "--channel ax of that run directory: modelled on ax" \
  || fail "--channel ax on a run directory: $(cat "$W/err")"
"$DENTSIM" fit "$W/inner_5dof_12k_2mm" --race inner --set model.type=2dof --json > "$W/over.json" 2>"$W/err" \
  && [ "$(json_get "$W/over.json" "j['model']")" = 2dof ] && ok "--set model.type overrides the run directory's" \
  || fail "--set over the run directory: $(cat "$W/err")"

# a real record (CWRU 130, 3 s excerpt, 0.007 in EDM pit on the outer race):
# no oracle for the size here (docs/validation.md reports it against the
# seeded diameter); the fit runs and its diameter lies in its interval
if "$DENTSIM" fit "$DS_DATA_DIR/cwru/12k_Drive_End_OR007_at6_0_130.mat" --race outer \
     --set model.type=5dof --json > "$W/cwru.json" 2>"$W/err"; then
  json_get "$W/cwru.json" "1 if j['diameter_interval_m'][0] <= j['diameter_m'] <= j['diameter_interval_m'][1] and j['passages'] > 300 else 0" \
    | grep -qx 1 && ok "CWRU 130: $(json_get "$W/cwru.json" "'%.3f mm in [%.3f, %.3f]' % (j['diameter_m']*1e3, j['diameter_interval_m'][0]*1e3, j['diameter_interval_m'][1]*1e3)") over its passages" \
    || fail "CWRU 130: $(cat "$W/cwru.json" | head -20)"
else
  fail "CWRU 130: dentsim fit failed: $(cat "$W/err")"
fi

expect_fail "--race sideways is refused" 2 "--race needs outer or inner" -- fit "$W/inner_5dof_12k_2mm" --race sideways
expect_fail "--shape none is refused" 2 "--shape needs dent or rectangular" -- fit "$W/inner_5dof_12k_2mm" --shape none
expect_fail "no FILE" 2 "no FILE given" -- fit
expect_fail "a missing file" 2 "$W/nothing" -- fit "$W/nothing" --race outer
"$DENTSIM" run --no-plots -o "$W/short" --set simulation.duration=0.05s >/dev/null 2>&1
expect_fail "a record of 5 passages is too short" 2 "at least 8 are needed" -- fit "$W/short" --race outer
finish

# test_fit.sh — dentsim fit sizes dents of known diameter (the oracle: the
# dent.diameter the recording was simulated with): within 10 % and inside
# the interval, on both races, 2-DOF and 5-DOF, 12 and 48 kHz, with slip
# and noise (the full grid is examples/fit_validation.py's, docs/validation.md);
# bad options and short records exit 2 naming what is wrong.  The recordings
# earlier methods failed and the depth and shoulder estimates are
# tests/test_fit_estimates.sh's.
. "$DS_SOURCE_DIR/tests/lib.sh"
W=$(mktemp -d "${TMPDIR:-/tmp}/ds_fit.XXXXXX")
trap 'rm -rf "$W"' EXIT
. "$DS_SOURCE_DIR/tests/lib_fit.sh"

FITARGS= INTERVAL=yes
# with 1 % slip at 48 kHz the diameter came out 2 % long (1.021 mm) while
# the model had no slip: the ringing from the neighbouring passages, which
# slip moves from passage to passage, averages out of the recording's
# passages and not out of such a model.  With the slip the lags show in the
# model (docs/model.md §14.3, Slip) it is within 1.5 % (0.9935 mm), and
# nearer the truth than the fit with the slip given as none
TOL=0.015 sized outer_2dof_48k_1mm_slip_20dB 1 outer 2dof 48 0.01 20dB
"$DENTSIM" fit "$W/outer_2dof_48k_1mm_slip_20dB" --race outer --set simulation.slip=0 --json \
  > "$W/noslip.json" 2>"$W/err" || fail "--set simulation.slip=0: $(cat "$W/err")"
json_get "$W/outer_2dof_48k_1mm_slip_20dB.json" "1 if j['slip_source'] == 'estimated' and 0.005 < j['slip_measured'] < 0.015 and 0.005 < j['slip'] < 0.015 and j['slip_target'] == j['slip_measured'] and 'with slip in the model' in j['method'] else 0" \
  | grep -qx 1 && ok "slip estimated: the lags show $(json_get "$W/outer_2dof_48k_1mm_slip_20dB.json" "j['slip_measured']") (simulated 0.01), the model fitted with slip" \
  || fail "slip: $(json_get "$W/outer_2dof_48k_1mm_slip_20dB.json" "(j.get('slip'), j.get('slip_source'), j.get('slip_measured'))")"
json_get "$W/noslip.json" "1 if j['slip_source'] == 'given' and j['slip'] == 0 and abs(j['diameter_m'] / 1e-3 - 1) > abs($(json_get "$W/outer_2dof_48k_1mm_slip_20dB.json" "j['diameter_m']") / 1e-3 - 1) else 0" \
  | grep -qx 1 && ok "--set simulation.slip=0: the model without slip, $(json_get "$W/noslip.json" "j['diameter_m']") m, farther from 1 mm" \
  || fail "--set simulation.slip=0: $(json_get "$W/noslip.json" "(j.get('slip'), j.get('slip_source'), j.get('diameter_m'))")"
# a slip given is what the model's lags are made to show (and its fit kept)
"$DENTSIM" fit "$W/outer_2dof_48k_1mm_slip_20dB" --race outer --set simulation.slip=0.01 --json \
  > "$W/slip1.json" 2>"$W/err" || fail "--set simulation.slip=0.01: $(cat "$W/err")"
json_get "$W/slip1.json" "1 if j['slip_source'] == 'given' and j['slip_target'] == 0.01 and 0.005 < j['slip'] < 0.015 and abs(j['diameter_m'] / 1e-3 - 1) <= 0.015 else 0" \
  | grep -qx 1 && ok "--set simulation.slip=0.01: given, the model's lags at 1 %, $(json_get "$W/slip1.json" "j['diameter_m']") m within 1.5 %" \
  || fail "--set simulation.slip=0.01: $(json_get "$W/slip1.json" "(j.get('slip'), j.get('slip_source'), j.get('slip_target'), j.get('diameter_m'))")"
sized inner_5dof_12k_2mm 2 inner 5dof 12 0 off
sized outer_2dof_48k_0.2mm 0.2 outer 2dof 48 0 off
# without slip the lags show none: no slip stage
json_get "$W/outer_2dof_48k_0.2mm.json" "1 if j['slip_source'] == 'none' and j['slip'] == 0 and j['slip_measured'] * j['period_s'] * j['sample_rate_hz'] < 0.5 else 0" \
  | grep -qx 1 && ok "no slip simulated: slip_source none, the lags show $(json_get "$W/outer_2dof_48k_0.2mm.json" "j['slip_measured']")" \
  || fail "no slip simulated: $(json_get "$W/outer_2dof_48k_0.2mm.json" "(j.get('slip'), j.get('slip_source'), j.get('slip_measured'))")"
# a passage of 1.4 samples does not resolve the depth (a wider, shallower
# dent looks alike: 0.438 mm when it was estimated): assumed, and said so
"$DENTSIM" run --no-plots -o "$W/small12" --set dent.diameter=0.2mm --set dent.race=inner \
  --set model.type=5dof --set simulation.sample_rate=12kHz --set simulation.duration=1s \
  --set dent.shoulder_location=0.12mm >/dev/null 2>&1
"$DENTSIM" fit "$W/small12" --race inner --json > "$W/inner_5dof_12k_0.2mm.json" 2>"$W/err"
json_get "$W/inner_5dof_12k_0.2mm.json" "1 if j['depth_source'] == 'too few samples' and j['shoulder_height_source'] == 'too few samples' and j['passage_samples'] < 4 and 'depth_interval_m' not in j and 'shoulder_height_interval_m' not in j else 0" \
  | grep -qx 1 && ok "0.2 mm at 12 kHz (1.4 samples): the depth and shoulder assumed, their source says why" \
  || fail "0.2 mm at 12 kHz: $(json_get "$W/inner_5dof_12k_0.2mm.json" "(j.get('depth_source'), j.get('passage_samples'))")"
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

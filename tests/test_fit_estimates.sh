# test_fit_estimates.sh — dentsim fit on the recordings each earlier method
# failed (the failure classes of the passages' alignment, docs/model.md
# §14.1, 14.3) and its depth and shoulder estimates (§14.5, 14.6), each
# checked against the dent the recording was simulated with; the forms
# of --set that fix the depth or the height.  tests/test_fit.sh holds
# the interface, the run-directory and the bad-input checks.
. "$DS_SOURCE_DIR/tests/lib.sh"
. "$DS_SOURCE_DIR/tests/lib_fit.sh"
W=$(mktemp -d "${TMPDIR:-/tmp}/ds_fit_est.XXXXXX")
trap 'rm -rf "$W"' EXIT

FITARGS= INTERVAL=yes
# the failure classes of the passages' alignment (docs/model.md §14.1),
# each of which the best-lag alignment with the bands from 0 Hz failed:
# at 0 dB, aligned onto noise (0.977 mm, interval 0.946-0.995 mm);
# (the outer race and 48 kHz are never folded: docs/model.md §14.1 step 5)
AVERAGING=aligned sized outer_2dof_48k_1mm_slip_0dB 1 outer 2dof 48 0.01 0dB
# the inner race with slip on the 2-DOF model, passages out of the load
# zone aligned onto noise (1.911 mm, 1.640-1.984; 0.946 mm, 0.883-0.975);
sized inner_2dof_12k_2mm_slip_20dB 2 inner 2dof 12 0.01 20dB
AVERAGING=aligned sized inner_2dof_48k_1mm_slip_20dB 1 inner 2dof 48 0.01 20dB
# the 5-DOF slow modes below fs/32, which slip smears (1.055 mm, 1.037-1.073)
sized outer_5dof_48k_1mm_slip_20dB 1 outer 5dof 48 0.01 20dB
# at 0 dB the lags' posteriors spread the recording's passages, which the
# model's are not: sized 1.119 mm (interval 0.228-1.242) until the model's
# average was smeared by the recording's lag kernel (docs/model.md §14.3)
sized outer_5dof_12k_1mm_slip_0dB 1 outer 5dof 12 0.01 0dB
# the inner race at 12 kHz, 0 dB, on the 5-DOF model: its passages out of
# the load zone carry noise only, and at 0 dB their lags' posteriors align
# them partly onto it: sized 4.43 mm (0.12-5.32) until the bands were
# fitted again with the passages folded and weighted by the load zone
# (docs/model.md §14.1, step 5)
AVERAGING="folded, load-weighted" sized inner_5dof_12k_1mm_slip_0dB 1 inner 5dof 12 0.01 0dB
# ... but not where the aligned fit spans under 4 samples: folded there,
# this 0.2 mm dent (1.4 samples) was sized 0.904 mm
AVERAGING=aligned DURATION=2s sized inner_2dof_12k_0.2mm_slip_20dB 0.2 inner 2dof 12 0.01 20dB
# ... nor where the folded fit's misfit is the higher: with weak noise the
# fold's slip smear, which the model lacks, fits worse and long (this 10 s
# record of a 0.7 mm dent: S 0.0037 against 0.0016, sized 0.910 mm folded)
AVERAGING=aligned DURATION=10s sized inner_2dof_12k_0.7mm_slip_20dB 0.7 inner 2dof 12 0.01 20dB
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
# given REC KEY VALUE_M GRID SET...: each --set form fixes the dent's KEY
# (depth or shoulder_height) at VALUE_M: assumed, not estimated (source
# given, no interval), and the method names only the other grid, GRID
given() {
  local rec=$1 key=$2 value=$3 grid=$4; shift 4
  local got
  for set in "$@"; do
    "$DENTSIM" fit "$W/$rec" --race outer --set "$set" --json > "$W/given.json" 2>"$W/err"
    got=$(json_get "$W/given.json" "(j.get('assumed_${key}_m'), j.get('${key}_source'), '${key}_interval_m' in j)")
    [ "$got" = "($value, 'given', False)" ] \
      && ok "--set '$set': the $key assumed (assumed_${key}_m $value, source given)" \
      || fail "--set '$set': $(cat "$W/err") $got"
  done
  json_get "$W/given.json" "j['method']" | grep -q "at each $grid of a grid" \
    && ok "$key given: the method names the $grid's grid only" \
    || fail "$key given: method '$(json_get "$W/given.json" "j['method']")'"
}
# in any form the configuration takes (dent1 is the first dent; spaces)
given outer_2dof_12k_1mm_shoulder3 shoulder_height 1e-06 depth \
  "dent.shoulder_height=1um" "dent1.shoulder_height=1um" " dent1 . shoulder_height = 1 um"
given outer_2dof_48k_1mm_depth2 depth 5e-06 "shoulder height" \
  "dent.depth=5um" "dent1.depth=5um" " dent . depth = 5 um"
finish

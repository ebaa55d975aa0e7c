# folio-bench --tiny: the report harness runs end to end and its figures are usable. Checks that
# configs.csv has every column and one row per configuration with no NaN or inf, that the other
# CSVs and the plot exist and the plot has one point per configuration, and that a bad option
# exits 2 with a message.
source "$FOLIO_SOURCE_DIR/tests/integration/common.bash"
[ -n "${FOLIO_BENCH:-}" ] || { echo "no folio-bench in this build"; exit 77; }
bench() { ${FOLIO_EMULATOR:-} "$FOLIO_BENCH" "$@"; }
rm -rf tiny
bench --tiny --out tiny > bench.out 2>&1
rc=$?
tail -n 3 bench.out
check "folio-bench --tiny exits 0" "$rc == 0"
expected="config,grid,precision,newton,constraint_hessian,dt,solver,cover,is_default,steps_solved,frame_ms,step_ms_median,step_ms_p99,assembly_ms,factor_ms,solve_ms,line_search_ms,collisions_ms,kkt_residual_median,kkt_residual_max,step_error_mm_median,step_error_mm_max,traj_rms_mm,traj_max_mm,traj_frames,traj_mismatch_frames,stretch_max_mean,stretch_rmse,dog_residual_max,penetration_max_mm,constraint_residual_max,nonfinite_frames,inertia_corrections,allocs_per_frame,kkt_size,kkt_bandwidth,state_bytes,left_before,left_after"
header=$(head -n 1 tiny/configs.csv 2>/dev/null)
check "configs.csv has every column" "\"$header\" == \"$expected\""
rows=$(($(wc -l < tiny/configs.csv) - 1))
check "configs.csv has the 5 tiny configurations ($rows rows)" "$rows == 5"
columns=$(printf '%s\n' "$expected" | awk -F, '{ print NF }')
# Configuration names are quoted and hold no commas; every row has every column filled.
bad=$(tail -n +2 tiny/configs.csv | awk -F, -v n="$columns" 'NF != n { c++ } { for (i = 1; i <= NF; i++) if ($i == "" ) c++ } END { print c + 0 }')
check "every row has $columns filled fields ($bad bad)" "$bad == 0"
nans=$(tail -n +2 tiny/configs.csv | grep -ciE '(^|,)(-?nan|-?inf)(,|$)')
check "no NaN or inf in configs.csv ($nans rows)" "$nans == 0"
default=$(awk -F, 'NR > 1 && $9 == 1' tiny/configs.csv | wc -l)
check "exactly one default configuration" "$default == 1"
allocs=$(awk -F, 'NR > 1 && $9 == 1 { print $34 }' tiny/configs.csv)
check "the default configuration allocates nothing per step ($allocs)" "$allocs == 0"
for f in solvers.csv boundary.csv scene_costs.csv bench.md error-vs-time.svg; do
  check "$f written" "$([ -s "tiny/$f" ] && echo 1 || echo 0) == 1"
done
solver_nans=$(tail -n +2 tiny/solvers.csv | grep -ciE '(^|,)(-?nan|-?inf)(,|$)')
check "no NaN in solvers.csv" "$solver_nans == 0"
points=$(grep -c '<circle' tiny/error-vs-time.svg)
check "the plot has one point per configuration ($points)" "$points == 5"
bench --frames 0 > bad.out 2>&1
rc=$?
check "a bad option exits 2" "$rc == 2"
check "and says which option" "$(grep -c -- '--frames' bad.out) >= 1"
finish

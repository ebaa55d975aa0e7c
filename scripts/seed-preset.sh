#!/usr/bin/env bash
# The "Seed preset" section of report/report.md (issue 10, part 9): the stretch of the seed's own
# model (book file `paper = seed`, tests/data/seed_book.ini) on the benchmark sequence, against the
# seed's reported 11 % mean maximal edge stretch and 1.8 % stretch RMSE, and what moves it: the
# contacts (after the step, the seed's, or inside it), Newton iterations, grid, time step, the
# seed's weights, and where folio's model is not the seed's (gravity's units, air drag, the
# projected Hessian).
#
#   scripts/report.sh seed       (or scripts/seed-preset.sh): only this section, ~1.5 min here
#   scripts/report.sh            runs it after the main report (REPORT_SKIP_SEED=1: not)
#
# Uses build/host/folio-sim (built here). Knobs: REPORT_DIR (default report).
# Writes the section between its markers in $REPORT_DIR/report.md (appended when absent) and the
# summary between the README's seed-preset-summary markers (only when REPORT_DIR is report).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/report-sections.bash
out=${REPORT_DIR:-report}
start=$(date +%s)
say() { printf 'seed-preset: [%4ss] %s\n' "$(( $(date +%s) - start ))" "$*" >&2; }

export CCACHE_BASEDIR=${CCACHE_BASEDIR:-/work}
cmake --preset host >/dev/null
nice cmake --build build/host -j2 --target folio-sim >/dev/null
sim=build/host/folio-sim
scene=tests/data/seed_book.ini
gesture=tests/data/bench.gesture
work=build/seed-preset
mkdir -p "$work" "$out"
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src tests scripts 2>/dev/null || echo "+uncommitted")
seed_max=0.11 seed_rmse=0.018   # the seed, Sec. 5

# run NAME SCENE [folio-sim args]: the JSON line of 750 frames of the benchmark sequence, and the
# per-phase figures (held / falling / lying) from the trace, into $work/NAME.{json,phases}.
run() {
  local name=$1 sc=$2
  shift 2
  "$sim" --scene "$sc" --gesture $gesture --frames 750 --json --trace "$@" 2>"$work/$name.trace" |
    tail -n 1 >"$work/$name.json"
  awk '$1 == "frame" {
         for (i = 1; i <= NF; ++i) { if ($i == "stretch") s = $(i + 1); if ($i == "rms") r = $(i + 1);
           if ($i == "held") h = $(i + 1); if ($i == "lying") l = $(i + 1); if ($i == "page") p = $(i + 1) }
         if (p == 1) { k = h == 1 ? "held" : (l == 1 ? "lying" : "falling"); c[k]++; sm[k] += s; sr[k] += r } }
       END { for (k in c) printf "%s %d %.4f %.5f\n", k, c[k], sm[k] / c[k], sr[k] / c[k] }' \
    "$work/$name.trace" >"$work/$name.phases"
  rm -f "$work/$name.trace"
}
val() { grep -o "\"$2\": [^,}]*" "$work/$1.json" | sed 's/^[^:]*: //; s/"//g'; }
r3() { awk -v x="$1" 'BEGIN { printf "%.3f", x }'; }
r4() { awk -v x="$1" 'BEGIN { printf "%.4f", x }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
# row LABEL NAME: one table row (stretch max mean, RMSE, their ratios to the seed's, held-only,
# pooled RMSE, largest stretch, turns, non-finite frames).
row() {
  local m r
  m=$(val "$2" stretch_max_mean) r=$(val "$2" stretch_rmse)
  echo "| $1 | $(r4 "$m") | $(r4 "$r") | $(ratio $seed_max "$m") | $(ratio $seed_rmse "$r") | $(r4 "$(val "$2" stretch_max_mean_held)") / $(r4 "$(val "$2" stretch_rmse_held)") | $(r4 "$(val "$2" stretch_rmse_pooled)") | $(r3 "$(val "$2" stretch_max)") | $(val "$2" left_leaves_before) -> $(val "$2" left_leaves_after) | $(val "$2" nonfinite_frames) |"
}
header() {
  echo "| $1 | stretch max mean | stretch RMSE | seed 0.11 / this | seed 0.018 / this | held frames only (max mean / RMSE) | RMSE pooled | largest | left leaves | non-finite |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
}
variant() {  # variant NAME KEY VALUE: the seed book with one [sim] or [weights] key changed
  sed "s/^$2 = .*/$2 = $3/" $scene >"$work/$1.ini"
  grep -q "^$2 = $3\$" "$work/$1.ini" || { echo "seed-preset: no key $2 in $scene" >&2; exit 1; }
}

say "the seed's configuration, converged, per grid"
run base $scene
run conv $scene --newton 30
run step $scene --contact step
run nocorr $scene --no-corrections
run nocorr-conv $scene --no-corrections --newton 30
run stepconv $scene --newton 30 --contact step
for g in 5x4 8x6 16x12 22x16; do
  variant "g$g" grid $g
  run "g$g" "$work/g$g.ini"
  run "g$g-conv" "$work/g$g.ini" --newton 30
  run "g$g-stepconv" "$work/g$g.ini" --newton 30 --contact step
done
say "time step, weights, model differences"
for d in 120 30 20; do run "dt$d" $scene --dt "$(awk -v d=$d 'BEGIN { printf "%.7f", 1 / d }')"; done
variant iso400 iso3d 400 && run iso400 "$work/iso400.ini"
variant iso40000 iso3d 40000 && run iso40000 "$work/iso40000.ini"
run iso400-conv "$work/iso400.ini" --newton 30 --contact step
run iso40000-conv "$work/iso40000.ini" --newton 30 --contact step
variant pos100 pos 100 && run pos100 "$work/pos100.ini"
variant pos1600 pos 1600 && run pos1600 "$work/pos1600.ini"
# The seed's g in its own units (9.81 per s^2 at a leaf width of 12) at this book's width.
g_seed=$(awk 'BEGIN { printf "%.4f", 9.81 * 0.148 / 12 }')
run gseed $scene --gravity "$g_seed"
run nodrag $scene --air-damping 0
run exact $scene --exact-hessian
run seedlike $scene --gravity "$g_seed" --air-damping 0 --exact-hessian
run nocorr-seedlike $scene --no-corrections --air-damping 0 --exact-hessian
run nocorr-dt30 $scene --no-corrections --dt 0.0333333
run double $scene --precision double
run physical tests/data/bench_book.ini

phase() {  # phase NAME: "held N frames a / b; falling ...; lying ..."
  awk '{ printf "%s%s %d frames %.4f / %.5f", (NR > 1 ? "; " : ""), $1, $2, $3, $4 }' "$work/$1.phases"
}
bm=$(val base stretch_max_mean) br=$(val base stretch_rmse)
cm=$(val conv stretch_max_mean) cr=$(val conv stretch_rmse)
sm=$(val stepconv stretch_max_mean) sr=$(val stepconv stretch_rmse)
nm=$(val nocorr-seedlike stretch_max_mean) nr=$(val nocorr-seedlike stretch_rmse)
fseed=$(awk -v a=$seed_max -v b="$nm" -v c=$seed_rmse -v d="$nr" 'BEGIN { x = a / b; y = c / d; if (1 / x > x) x = 1 / x; if (1 / y > y) y = 1 / y; printf "%.2f", (x > y ? x : y) }')
fconv=$(awk -v a=$seed_max -v b="$cm" -v c=$seed_rmse -v d="$cr" 'BEGIN { x = a / b; y = c / d; if (1 / x > x) x = 1 / x; if (1 / y > y) y = 1 / y; printf "%.2f", (x > y ? x : y) }')
fmax=$(awk -v a=$seed_max -v b="$bm" -v c=$seed_rmse -v d="$br" 'BEGIN { x = a / b; y = c / d; if (1 / x > x) x = 1 / x; if (1 / y > y) y = 1 / y; printf "%.2f", (x > y ? x : y) }')

md=$work/seed-preset.md
{
  echo "<!-- seed-preset:begin -->"
  echo "## Seed preset"
  echo
  echo "Generated by \`scripts/report.sh seed\` ($(( ($(date +%s) - start + 59) / 60 )) min on this machine) on $(date -u '+%Y-%m-%d %H:%M UTC') from commit $commit."
  echo
  echo "The seed (Sec. 5): \"When turning the active page, on average, the maximal stretch of an edge is 11 % and the RMSE is 1.8 %\" (Fig. 15: \"RMSE over all edges\"), with its default weights (w_bend3D 120, w_bend2D 200, w_glue 600, w_iso3D 4000, w_pos 400), unit page mass spread uniformly, page width 12, thickness 0.0075, an 11x8 page, 15 midline nodes, one Newton step (Eq. 4), a line search, collisions resolved after each step by moving the page's nodes out of the blocks (Sec. 3.4). It does not give its time step, its gravity's value in its units, or the inputs the figures were measured on (its benchmark is a 750-frame pre-recorded sequence)."
  echo
  echo "folio's measures (\`folio-sim --json\`): the stretch of an edge is |l / l0 - 1| (the same edges as the seed's isometry term, Eq. 13: grid neighbours of the active page); \`stretch_max_mean\` = the largest over the edges in a frame, averaged over the frames with an active page; \`stretch_rmse\` = the RMS of l / l0 - 1 over the edges in a frame, averaged over those frames. That is the seed's wording. Two readings it leaves open are printed beside them: only the frames the page is held (\"when turning\"), and one RMSE pooled over every edge of every frame. A third, strain of the squared length (l^2 / l0^2 - 1, the argument of Eq. 13), would be about twice folio's figures (e (2 + e) for a strain e)."
  echo
  echo "Scene: \`$scene\` (\`paper = seed\`: the seed's weights converted to SI by \`src/sim/params.cpp\` with a length unit of width / 12, the unit mass the leaf's, seconds as they are; the benchmark's 200-leaf A5 book, soft cover, 11x8, dt 1/60 s, float, \`contact = project\`: the seed's collisions after the step), gesture \`$gesture\` (750 frames: a forward turn, a backward turn near the top corner, a peek, a slow 3 s drag, a flick). Per-frame figures from \`folio-sim --trace\`."
  echo
  echo "### The seed's configuration (11x8, 1/60 s, one Newton step, contacts after the step)"
  echo
  header configuration
  row "seed preset, 1 Newton step, contacts after the step" base
  row "the same without folio's corrections (the seed's step: Eq. 4, then the collisions)" nocorr
  row "the seed's scheme, no air drag, exact Hessian" nocorr-seedlike
  row "seed preset, 30 Newton steps, contacts after the step" conv
  row "the same without folio's corrections" nocorr-conv
  row "seed preset, 1 Newton step, contacts in the step" step
  row "seed preset, 30 Newton steps, contacts in the step" stepconv
  row "seed preset, double" double
  row "physical default (\`tests/data/bench_book.ini\`, contact auto)" physical
  echo
  echo "folio's step on the seed preset stretches less than the seed reports, within a factor $fmax (stretch max mean $(r4 "$bm") against 0.11, RMSE $(r4 "$br") against 0.018). folio's step is not quite the seed's: when the collision pass leaves a DOG row more than 0.05 off, or while a released page settles on a block, it runs up to 3 more Newton iterations from the projected nodes (\`--no-corrections\`: none, the seed's Eq. 4 and Sec. 3.4 as written); without them, with no air drag and the exact Hessian as the seed's, the preset comes within a factor $fseed ($(r4 "$nm"), $(r4 "$nr")). The step solved to convergence before the collision pass comes within a factor $fconv ($(r4 "$cm"), $(r4 "$cr")). With the contacts inside the step (\`contact = step\`, folio's default above one Newton step) the stretch falls to $(r4 "$(val step stretch_max_mean)") at one Newton step and $(r4 "$sm") converged. So most of the stretch is the collision pass after the step: the step ends with page nodes inside a block (the deeper, the closer it is solved), the pass moves each node out on its own, and the soft isometry pulls the edges back only in the frames after; the isometry weight hardly enters (the next tables). By phase (frames, stretch max mean / RMSE), one step: $(phase base); converged, contacts after the step: $(phase conv); converged, contacts in the step: $(phase stepconv)."
  echo
  echo "### Grid (dt 1/60 s)"
  echo
  echo "| grid | 1 step: max mean / RMSE | 30 steps: max mean / RMSE | 30 steps, contacts in the step: max mean / RMSE |"
  echo "|---|---|---|---|"
  for g in 5x4 8x6 11x8 16x12 22x16; do
    n=g$g c=g$g-conv t=g$g-stepconv
    [ $g = 11x8 ] && n=base c=conv t=stepconv
    echo "| $g | $(r4 "$(val $n stretch_max_mean)") / $(r4 "$(val $n stretch_rmse)") | $(r4 "$(val $c stretch_max_mean)") / $(r4 "$(val $c stretch_rmse)") | $(r4 "$(val $t stretch_max_mean)") / $(r4 "$(val $t stretch_rmse)") |"
  done
  echo
  echo "The seed's isometry term is w_iso3D (l^2 - l0^2)^2 per edge, about 4 w_iso3D l0^4 e^2 for a strain e: its stiffness falls as l0^4 per edge, as 1/N^2 summed over the page, while the seed's bending, gravity and grab do not scale with the grid, so a finer grid of the seed's model is a softer page (the last column grows with the grid)."
  echo
  echo "### Time step, weights, model differences (11x8, one Newton step)"
  echo
  header variant
  row "dt 1/120 s" dt120
  row "dt 1/60 s (the preset)" base
  row "dt 1/30 s" dt30
  row "dt 1/20 s" dt20
  row "w_iso3D 400 (x0.1)" iso400
  row "w_iso3D 40000 (x10)" iso40000
  row "w_iso3D 400, 30 Newton steps, contacts in the step" iso400-conv
  row "w_iso3D 40000, 30 Newton steps, contacts in the step" iso40000-conv
  row "w_pos 100 (x0.25)" pos100
  row "w_pos 1600 (x4)" pos1600
  row "gravity $g_seed m/s^2 (the seed's 9.81 per s^2 in its units)" gseed
  row "no air drag (the seed has none)" nodrag
  row "exact Hessian (folio drops the isometry's and glue's indefinite parts)" exact
  row "all three" seedlike
  row "dt 1/30 s, no corrections" nocorr-dt30
  echo
  echo "Where it differs and why: (1) how far the step leaves the page inside the blocks before the collision pass and how much of that is repaired in the step: folio's corrections take back $(awk -v a="$bm" -v b="$(val nocorr stretch_max_mean)" 'BEGIN { printf "%.0f", 100 * (1 - a / b) }') % of the one-step stretch max mean, the step solved to convergence leaves the page deeper (it has nothing to keep it out) and stretches as much as the seed reports, a longer time step lets it fall deeper (the dt rows; the seed does not give its dt); (2) w_iso3D moves the one-step stretch little (its equilibrium with the contacts in the step, the 30-step rows, moves with it); (3) gravity: folio keeps 9.81 m/s^2 in SI, the seed's g in its own units is not stated; (4) folio's air drag and projected Hessian are not the seed's; (5) the gesture: the seed's inputs are unknown. In the node dumps of frames 20, 150, 300 and 331 (\`--frames N --dump-nodes\`) the largest strains sit on the x edges of the page's top and bottom rows (seed Fig. 15: the bottom edge), stretched or compressed."
  echo "<!-- seed-preset:end -->"
} >"$md"

readme_md=$work/seed-preset-readme.md
{
  echo "<!-- seed-preset-summary:begin -->"
  echo "Seed preset (\`scripts/report.sh seed\`, commit $commit; the report's [Seed preset](report/report.md#seed-preset) section): \`$scene\` on the benchmark sequence, 11x8, dt 1/60 s, float: stretch max mean $(r4 "$bm") and stretch RMSE $(r4 "$br") with folio's step (one Newton step, the collisions after it, folio's corrections; the seed: 0.11 and 0.018; within a factor $fmax), $(r4 "$nm") and $(r4 "$nr") without folio's corrections, air drag and Hessian projection (within a factor $fseed), $(r4 "$cm") and $(r4 "$cr") solved to convergence before the collisions (within a factor $fconv), $(r4 "$sm") and $(r4 "$sr") converged with the contacts in the step; at dt 1/30 s $(r4 "$(val dt30 stretch_max_mean)") and $(r4 "$(val dt30 stretch_rmse)"); at 22x16 $(r4 "$(val g22x16 stretch_max_mean)") and $(r4 "$(val g22x16 stretch_rmse)")."
  echo "<!-- seed-preset-summary:end -->"
} >"$readme_md"

if [ "$out" = report ] && grep -q '<!-- seed-preset-summary:begin -->' README.md; then
  replace_section README.md seed-preset-summary "$readme_md"
fi
if [ -f "$out/report.md" ] && grep -q '<!-- seed-preset:begin -->' "$out/report.md"; then
  replace_section "$out/report.md" seed-preset "$md"
elif [ -f "$out/report.md" ] && grep -q '<!-- device-cost:begin -->' "$out/report.md"; then
  # Before the Device cost section, where scripts/report.sh puts it.
  awk -v f="$md" '/<!-- device-cost:begin -->/ { while ((getline l < f) > 0) print l; print "" } { print }' \
    "$out/report.md" >"$out/report.md.new"
  mv "$out/report.md.new" "$out/report.md"
else
  { [ -f "$out/report.md" ] && echo; cat "$md"; } >>"$out/report.md"
fi
say "done: the Seed preset section of $out/report.md ($md)"

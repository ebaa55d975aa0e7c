#!/usr/bin/env bash
# The seed preset (tests/data/seed_book.ini, `paper = seed`) against the seed paper's stretch
# figures (issue 10 part 9; the report's "Seed preset" section has the whole sequence and why they
# differ). Cheap: the benchmark sequence's first three gestures (forward turn, backward turn, peek)
# at the seed's one Newton step, and its first 20 frames converged.
source "$(dirname "$0")/common.bash"
book=$FOLIO_SOURCE_DIR/tests/data/seed_book.ini
gesture=$FOLIO_SOURCE_DIR/tests/data/bench.gesture

# One Newton step (the seed's Eq. 4): within a factor 3 of the seed's 0.11 mean maximal edge
# stretch and 0.018 RMSE (measured 0.054 and 0.0097 here; the whole sequence 0.047 and 0.0084).
# The physical model (paper = copy) stretches half as much (0.025, 0.0056) and fails; w_iso3D = 0
# blows up.
out=$(sim --scene "$book" --gesture "$gesture" --frames 370 --json) || { echo "FAIL one step: exit $?"; exit 1; }
echo "one step: $(printf '%s\n' "$out" | tail -n 1)"
smean=$(json stretch_max_mean); srms=$(json stretch_rmse); nonfinite=$(json nonfinite_frames)
check "one step: no non-finite frame" "$nonfinite == 0"
check "one step: stretch_max_mean $smean within 3x of the seed's 0.11" "$smean >= 0.11 / 3 && $smean <= 0.11 * 3"
check "one step: stretch_rmse $srms within 3x of the seed's 0.018" "$srms >= 0.018 / 3 && $srms <= 0.018 * 3"

# Converged (30 Newton steps) with the contacts inside the step, the stretch is the isometry
# weight's equilibrium against the hand, which the one-step figures (mostly the collision pass
# after the step) hardly see: w_iso3D x0.1 or x10 stays within 3x there. Measured 0.0057 and
# 0.0014; x0.1: 0.032 and 0.0085, x10: 0.0026 and 0.00053. A factor 2 each way.
out=$(sim --scene "$book" --gesture "$gesture" --frames 20 --newton 30 --contact step --json) || { echo "FAIL converged: exit $?"; exit 1; }
echo "converged: $(printf '%s\n' "$out" | tail -n 1)"
smean=$(json stretch_max_mean); srms=$(json stretch_rmse)
check "converged: stretch_max_mean $smean in [0.0029, 0.0114]" "$smean >= 0.0029 && $smean <= 0.0114"
check "converged: stretch_rmse $srms in [0.0007, 0.0028]" "$srms >= 0.0007 && $srms <= 0.0028"
finish

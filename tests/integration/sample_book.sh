#!/usr/bin/env bash
# The committed sample book is what folio-typeset makes of its text (so nobody edits
# manual.txt and forgets scripts/make-sample-book.sh), and the typesetter's bad input exits 2
# with one line naming file:line.
source "$(dirname "$0")/common.bash"
w=${FOLIO_WORK_DIR:-$(mktemp -d)}
cd "$w" && rm -rf ./*
[ -n "${FOLIO_TYPESET:-}" ] || { echo "no FOLIO_TYPESET (folio-typeset is built on hosts with FreeType)"; exit 77; }
[ -f /usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf ] || { echo "fonts-dejavu-core missing"; exit 77; }
sample=$FOLIO_SOURCE_DIR/assets/sample
leaves=$(sed -n 's/^leaves *= *\([0-9]*\).*/\1/p' "$sample/book.ini")

out=$("$FOLIO_TYPESET" --in "$sample/src/manual.txt" --out pages --size 990x1404 --pad-to $((2 * leaves)) 2>&1); rc=$?
echo "$out" | tail -n 1
check "typeset: exit $rc" "$rc == 0"
check "typeset: $(ls pages | wc -l) pages for $leaves leaves" "$(ls pages | wc -l) == 2 * $leaves"
check "committed: $(ls "$sample/pages" | wc -l) pages" "$(ls "$sample/pages" | wc -l) == 2 * $leaves"
differ=0
for f in pages/*.png; do
  cmp -s "$f" "$sample/pages/$(basename "$f")" || { differ=$((differ + 1)); echo "differs: $(basename "$f")"; }
done
check "committed pages match the text ($differ differ; run scripts/make-sample-book.sh)" "$differ == 0"
check "sample pages under 4 MB ($(du -sk "$sample/pages" | cut -f1) kB)" "$(du -sk "$sample/pages" | cut -f1) < 4096"

expect_error() {  # expect_error DESCRIPTION PATTERN ARGS...
  local what=$1 pattern=$2; shift 2
  local err rc
  err=$("$FOLIO_TYPESET" "$@" 2>&1 >/dev/null); rc=$?
  if [ "$rc" -eq 2 ] && [ "$(printf '%s\n' "$err" | grep -c .)" -eq 1 ] && printf '%s' "$err" | grep -Eq -- "$pattern"; then
    echo "ok   $what: $err"
  else
    echo "FAIL $what: exit $rc, stderr: $err"; fails=$((fails + 1))
  fi
}
printf '# A chapter\n\ntext\n@frobnicate 3\n' > bad_command.txt
printf '# A chapter\n@figure dog 99 caption\n' > bad_number.txt
printf 'text\n\n@figure teapot 0.3 caption\n' > bad_figure.txt
printf '# One\n\ntext\n# Two\n\nmore\n# Three\n' > long.txt
printf '# A chapter\n    %0200d\n' 0 > wide.txt
expect_error "unknown command" "bad_command.txt:4: unknown command '@frobnicate'" --in bad_command.txt --out o1
expect_error "figure size" "bad_number.txt:2: expected a number" --in bad_number.txt --out o2
expect_error "unknown figure" "bad_figure.txt:3: unknown figure 'teapot'" --in bad_figure.txt --out o7
expect_error "more pages than --pad-to" "long.txt: the text needs 5 pages, more than --pad-to 4" --in long.txt --out o3 --pad-to 4
expect_error "code line too wide" "wide.txt:2: code line too wide" --in wide.txt --out o4
expect_error "missing text" "nothere.txt: " --in nothere.txt --out o5
expect_error "bad --size" "--size needs WxH" --in long.txt --out o6 --size 10x10
finish

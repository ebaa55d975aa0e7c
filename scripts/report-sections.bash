# Sourced by scripts/report.sh, scripts/device-cost.sh and scripts/seed-preset.sh: the generated
# sections of README.md and report/report.md sit between "<!-- NAME:begin -->" and
# "<!-- NAME:end -->" lines.

# replace_section FILE NAME CONTENT: FILE's lines from NAME's begin marker through its end marker
# become CONTENT's lines (CONTENT carries both markers itself).
replace_section() {
  awk -v f="$3" -v b="<!-- $2:begin -->" -v e="<!-- $2:end -->" \
    'index($0, b) { while ((getline l < f) > 0) print l; skip = 1 } index($0, e) { skip = 0; next } !skip' \
    "$1" > "$1.new"
  mv "$1.new" "$1"
}

#!/usr/bin/env bash
# folio-pack end to end: a hand-written PDF and a folder of PNG/JPEG images become book folders
# that load (folio-sim reads their book.ini, [pages] included); bad input exits 2 with one line
# naming the culprit and leaves no folder, finished or partial, behind.
source "$(dirname "$0")/common.bash"
w=${FOLIO_WORK_DIR:-$(mktemp -d)}
cd "$w" && rm -rf ./*
if [ -z "${FOLIO_PACK:-}" ]; then echo "no FOLIO_PACK (folio-pack not built)"; exit 77; fi
command -v pdftoppm >/dev/null && command -v pdfinfo >/dev/null || { echo "poppler-utils missing"; exit 77; }
# Under qemu-user one worker (--jobs 1; a later --jobs wins): qemu-user emulates the clone() of
# posix_spawn as a fork of its whole multithreaded process, and two threads spawning pdftoppm at
# once hung there (seen on aarch64: one thread at 100 % CPU for 10 min, no child running).
# With PACK_PATH set, folio-pack runs with PATH=$PACK_PATH alone (env looks the emulator up there).
pack() { ${PACK_PATH:+env PATH=$PACK_PATH} ${FOLIO_EMULATOR:-} "$FOLIO_PACK" ${FOLIO_EMULATOR:+--jobs 1} "$@"; }
# bin DIR: a folder for PACK_PATH holding pdfinfo and the emulator, but no pdftoppm.
bin() {
  mkdir -p "$1" && ln -sf "$(command -v pdfinfo)" "$1/"
  if [ -n "${FOLIO_EMULATOR:-}" ]; then ln -sf "$(command -v ${FOLIO_EMULATOR%% *})" "$1/"; fi
}

# A valid PDF 1.4 with three 200 x 300 pt pages, a byte-exact xref table. Page 1 has a black
# rectangle at x 50..150, y 50..200 (PDF units, y up); page 3 a blue one at x 120..180, y 20..60
# (the only colour: dark in channel 0 and as gray).
make_pdf() {  # make_pdf FILE
  local objs=() out=$1
  objs+=("<< /Type /Catalog /Pages 2 0 R >>")
  objs+=("<< /Type /Pages /Kids [3 0 R 5 0 R 7 0 R] /Count 3 >>")
  local contents=("0 0 0 rg 50 50 100 150 re f" "" "0 0 1 rg 120 20 60 40 re f")
  local p
  for p in 0 1 2; do
    local c=${contents[$p]}
    objs+=("<< /Type /Page /Parent 2 0 R /MediaBox [0 0 200 300] /Contents $((4 + 2 * p)) 0 R /Resources << >> >>")
    objs+=("<< /Length ${#c} >>
stream
$c
endstream")
  done
  local body="%PDF-1.4
" offsets=() i
  for i in "${!objs[@]}"; do
    offsets+=("$(printf '%s' "$body" | wc -c)")
    body+="$((i + 1)) 0 obj
${objs[$i]}
endobj
"
  done
  local xref; xref=$(printf '%s' "$body" | wc -c)
  body+="xref
0 $((${#objs[@]} + 1))
0000000000 65535 f 
"
  for i in "${offsets[@]}"; do body+="$(printf '%010d' "$i") 00000 n 
"; done
  body+="trailer
<< /Size $((${#objs[@]} + 1)) /Root 1 0 R >>
startxref
$xref
%%EOF
"
  printf '%s' "$body" > "$out"
}

# pixel FILE X Y: channel 0 of an 8-bit PNG at (X, Y), decoded with Python's zlib (no imaging
# library needed); empty when python3 is missing, and the pixel checks are skipped.
pixel() {
  command -v python3 >/dev/null || return 0
  python3 - "$@" <<'PY'
import struct, sys, zlib
path, px, py = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
data = open(path, 'rb').read()
pos, idat, w = 8, b'', 0
while pos < len(data):
    n, kind = struct.unpack('>I4s', data[pos:pos + 8])
    chunk = data[pos + 8:pos + 8 + n]
    if kind == b'IHDR':
        w, h, depth, ctype = struct.unpack('>IIBB', chunk[:10])
        ch = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
    elif kind == b'IDAT':
        idat += chunk
    pos += 12 + n
raw, stride, prev, rows = zlib.decompress(idat), w * ch, bytearray(w * ch), []
for y in range(py + 1):
    f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - ch] if i >= ch else 0
        b, c = prev[i], prev[i - ch] if i >= ch else 0
        pred = [0, a, b, (a + b) // 2, a if abs(b - c) <= abs(a - c) and abs(b - c) <= abs(a + b - 2 * c) else 0][f]
        if f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
        line[i] = (line[i] + pred) & 255
    rows.append(line)
    prev = line
print(rows[py][px * ch])
PY
}
dark() {  # dark DESCRIPTION FILE X Y
  local v; v=$(pixel "$2" "$3" "$4")
  [ -z "$v" ] && { echo "skip $1 (no python3)"; return; }
  check "$1: pixel ($3, $4) = $v is ink" "$v < 60"
}
light() {
  local v; v=$(pixel "$2" "$3" "$4")
  [ -z "$v" ] && { echo "skip $1 (no python3)"; return; }
  check "$1: pixel ($3, $4) = $v is paper" "$v > 200"
}
# sc V S: V scaled by S, an integer pixel coordinate.
sc() { awk -v v="$1" -v s="$2" 'BEGIN { printf "%d", v * s }'; }
# pngtype FILE: the IHDR's colour type (0 gray, 2 RGB).
pngtype() { od -An -tu1 -j25 -N1 "$1" | tr -d ' '; }
# pngsize FILE: WxH from the IHDR.
pngsize() { od -An -tu1 -j16 -N8 "$1" | awk '{print $3*256+$4 "x" $7*256+$8}'; }
# choice OUT CAMERA DISPLAY: checks folio-pack's "pages rendered at WxH px (CAMERA camera at
# DISPLAY: page AxB px on screen; ...)" line against the page image FILE=$4 and sets W and H:
# the images are that size and at least the page on screen (ceil >= the rounded figure).
choice() {
  local line; line=$(echo "$1" | grep -E "^folio-pack: pages rendered at [0-9]+x[0-9]+ px \($2 camera at $3: page [0-9]+x[0-9]+ px on screen; page textures up to [0-9]+x[0-9]+\)$")
  check "$5: the chosen size is printed ($2 camera at $3)" "$(echo "$line" | grep -c .) == 1"
  W=$(echo "$line" | sed -E 's/.* at ([0-9]+)x([0-9]+) px .*/\1/'); H=$(echo "$line" | sed -E 's/.* at ([0-9]+)x([0-9]+) px .*/\2/')
  local ow oh; ow=$(echo "$line" | sed -E 's/.*page ([0-9]+)x([0-9]+) px on screen.*/\1/'); oh=$(echo "$line" | sed -E 's/.*page ([0-9]+)x([0-9]+) px on screen.*/\2/')
  check "$5: page image $(pngsize "$4") is the chosen ${W:-?}x${H:-?}" "\"$(pngsize "$4")\" == \"${W:-0}x${H:-0}\""
  check "$5: ${W:-0}x${H:-0} covers the page on screen (${ow:-?}x${oh:-?})" "${W:-0} >= ${ow:-1} && ${H:-0} >= ${oh:-1}"
}
ini() { sed -n "s/^$2 *= *\([^ #]*\).*/\1/p" "$1"; }
loads() {  # the book file parses and its scene simulates one frame
  if sim --scene "$1/book.ini" --frames 1 >/dev/null 2>sim.err; then echo "ok   $1 loads in folio-sim"
  else echo "FAIL $1 does not load: $(cat sim.err)"; fails=$((fails + 1)); fi
}

# --- a PDF: 3 pages for an 800x600 display (landscape: the spread camera), at the size folio
# shows a page at rest, the PDF's own aspect (2:3).
make_pdf doc.pdf
pdfinfo doc.pdf 2>&1 | grep -q "^Pages: *3" || { echo "FAIL the test PDF is not a valid 3-page PDF"; exit 1; }
out=$(pack --pdf doc.pdf --display 800x600 --out pdfbook --gray 2>pack.err); rc=$?
echo "$out" | grep "pages rendered"; echo "$out" | tail -n 1
check "pdf: exit $rc" "$rc == 0"
check "pdf: progress reported" "$(echo "$out" | grep -c 'folio-pack: wrote page') >= 1"
check "pdf: the pack time on the last line" "$(echo "$out" | tail -n 1 | grep -Ec 'packed in [0-9.]+ s \([0-9.]+ s a page, [0-9]+ jobs?\)$') == 1"
check "pdf: leaves = $(ini pdfbook/book.ini leaves)" "$(ini pdfbook/book.ini leaves) == 2"
check "pdf: count = 3 with fill = blank" "$(ini pdfbook/book.ini count) == 3 && \"$(ini pdfbook/book.ini fill)\" == \"blank\""
check "pdf: width_mm $(ini pdfbook/book.ini width_mm) = 200 pt" "$(ini pdfbook/book.ini width_mm) > 70.4 && $(ini pdfbook/book.ini width_mm) < 70.8"
check "pdf: three page images" "$(ls pdfbook/pages | wc -l) == 3"
check "pdf: --gray writes every page gray" "$(pngtype pdfbook/pages/003.png) == 0 && $(echo "$out" | tail -n 1 | grep -c ': pages 3 (3 gray), ') == 1"
check "pdf: no temporary files left" "$(ls -a | grep -c partial) == 0 && $(ls pdfbook | wc -l) == 2"
choice "$out" spread 800x600 pdfbook/pages/001.png pdf
check "pdf: ${W}x${H} is 2:3" "$(( (3 * W - 2 * H) * (3 * W - 2 * H) )) <= 9"
# Page 1's rectangle: x 50..150 pt, y 50..200 pt up, of 200x300 pt (as pixels of a 400x600 page:
# x 100..300, y 200..500 down), scaled to the page's width.
s=$(awk -v w="$W" 'BEGIN { print w / 400 }')
dark "pdf page 1 inside the rectangle" pdfbook/pages/001.png "$(sc 200 "$s")" "$(sc 350 "$s")"
light "pdf page 1 left of it" pdfbook/pages/001.png "$(sc 60 "$s")" "$(sc 350 "$s")"
light "pdf page 1 below it" pdfbook/pages/001.png "$(sc 200 "$s")" "$(sc 540 "$s")"
light "pdf page 2 is blank" pdfbook/pages/002.png "$(sc 200 "$s")" "$(sc 350 "$s")"
dark "pdf page 3 its own rectangle" pdfbook/pages/003.png "$(sc 300 "$s")" "$(sc 520 "$s")"
loads pdfbook
# A portrait display: the page camera, one page most of the screen's width (more than the half
# a spread would give it).
out=$(pack --pdf doc.pdf --display 300x400 --out portrait 2>pack.err); rc=$?
echo "$out" | grep "pages rendered"
check "portrait: exit $rc ($(cat pack.err))" "$rc == 0"
choice "$out" page 300x400 portrait/pages/001.png portrait
check "portrait: the page ${W:-0} px wide, more than half of 300" "${W:-0} > 150"
# Pages without colour are written gray (one channel), the blue rectangle's page in colour.
check "portrait: pages 1-2 gray, page 3 in colour (types $(pngtype portrait/pages/001.png) $(pngtype portrait/pages/002.png) $(pngtype portrait/pages/003.png))" \
  "$(pngtype portrait/pages/001.png) == 0 && $(pngtype portrait/pages/002.png) == 0 && $(pngtype portrait/pages/003.png) == 2"
check "portrait: the summary counts 2 gray pages" "$(echo "$out" | tail -n 1 | grep -c ': pages 3 (2 gray), ') == 1"
# --rtl: the same book marked right to left ([book] direction = rtl), pages in the PDF's order.
out=$(pack --pdf doc.pdf --display 200x150 --dpi 30 --rtl --out rtlbook 2>pack.err); rc=$?
check "rtl: exit $rc ($(cat pack.err))" "$rc == 0"
check "rtl: direction = rtl in [book]" "\"$(ini rtlbook/book.ini direction)\" == \"rtl\" && \"$(ini pdfbook/book.ini direction)\" == \"\""
s=$(awk -v w="$(pngsize rtlbook/pages/001.png | cut -dx -f1)" 'BEGIN { print w / 100 }')
dark "rtl: page 1 first" rtlbook/pages/001.png "$(sc 50 "$s")" "$(sc 88 "$s")"
loads rtlbook

# --- pages in parallel: --jobs 2 writes what --jobs 1 writes, with the same progress lines (a
# 24-page PDF: every tenth is reported, in order), and leaves no scratch behind. Natively only
# (the host stage; see pack() for qemu-user).
if [ -z "${FOLIO_EMULATOR:-}" ]; then
pdfunite doc.pdf doc.pdf doc.pdf doc.pdf doc.pdf doc.pdf doc.pdf doc.pdf long.pdf
out1=$(pack --pdf long.pdf --display 800x600 --out long1 --jobs 1 2>pack.err); rc1=$?
out2=$(pack --pdf long.pdf --display 800x600 --out long2 --jobs 2 2>pack.err); rc2=$?
check "jobs: exit $rc1 and $rc2 ($(cat pack.err))" "$rc1 == 0 && $rc2 == 0"
same() { diff -r "$1" "$2" >/dev/null && echo 1 || echo 0; }
check "jobs: the same page images" "$(same long1/pages long2/pages) == 1"
echo "$out1" | sed '$d' > progress1; echo "$out2" | sed '$d' > progress2
check "jobs: the same progress lines" "$(same progress1 progress2) == 1"
check "jobs: every tenth page written, in order" "$(grep -c 'rendered page' progress2) == 0 && $(grep -c 'wrote page' progress2) == 12 && \"$(tail -n 1 progress2)\" == \"folio-pack: wrote page 24/24\""
check "jobs: only the book left" "$(ls long2 | wc -l) == 2 && $(ls -a | grep -c partial) == 0"
else
  echo "note: --jobs 2 against --jobs 1 runs on the host only (qemu-user, see pack())"
fi

# --- bounded work in flight: a pdftoppm that logs each run (its pages, and the rendered pages
# already waiting in its folder) and fails on purpose from page $FAIL_FROM on.
bin logbin
cat > logbin/pdftoppm <<EOF
#!/bin/bash
real=$(command -v pdftoppm)
EOF
cat >> logbin/pdftoppm <<'EOF'
f=0 l=0 prev= root=
for a in "$@"; do [ "$prev" = -f ] && f=$a; [ "$prev" = -l ] && l=$a; prev=$a root=$a; done
shopt -s nullglob; waiting=("${root%/*}"/*)
echo "$((l - f + 1)) ${#waiting[@]}" >> "$RUNLOG"
if [ -n "${FAIL_FROM:-}" ] && [ "$l" -ge "$FAIL_FROM" ]; then echo "Syntax Error: fake failure at page $l" >&2; exit 1; fi
exec "$real" "$@"
EOF
chmod +x logbin/pdftoppm
# 12 small pages (a low --dpi keeps it quick under qemu-user): runs of 3 with one worker, 2 with two.
pdfunite doc.pdf doc.pdf doc.pdf doc.pdf mid.pdf
export RUNLOG=$PWD/runs.log
rm -f runs.log
PACK_PATH=$PWD/logbin pack --pdf mid.pdf --display 200x150 --dpi 30 --out logged >/dev/null 2>pack.err; rc=$?
check "in flight: exit $rc ($(cat pack.err))" "$rc == 0"
check "in flight: 12 pages written" "$(ls logged/pages 2>/dev/null | wc -l) == 12"
check "in flight: the runs cover 12 pages" "$(awk '{ n += $1 } END { print n + 0 }' runs.log) == 12"
check "in flight: runs of 1..4 pages" "$(awk '$1 < 1 || $1 > 4' runs.log | wc -l) == 0 && $(wc -l < runs.log) >= 4"
check "in flight: no rendered page waiting when a run starts" "$(awk '$2 != 0' runs.log | wc -l) == 0"

# --- a folder of images, in natural order (page2 before page10), PNG and JPEG mixed, for a
# display whose half is wider than the pages (the spread camera fits them by their height).
mkdir imgs
pdftoppm -r 36 -png doc.pdf raw    # 100x150 px each
mv raw-1.png imgs/page1.png; pdftoppm -r 36 -jpeg -f 2 -l 2 doc.pdf imgs/j; mv imgs/j-2.jpg imgs/page2.jpg
mv raw-3.png imgs/page10.png; rm -f raw-*.png
echo "not an image" > imgs/notes.txt   # other files are ignored
out=$(pack --images imgs --display 1000x300 --out imgbook --height-mm 150 2>pack.err); rc=$?
echo "$out" | tail -n 1
check "images: exit $rc ($(cat pack.err))" "$rc == 0"
check "images: leaves 2, count 3" "$(ini imgbook/book.ini leaves) == 2 && $(ini imgbook/book.ini count) == 3"
check "images: height_mm 150, width_mm 100" "$(ini imgbook/book.ini height_mm) == 150 && $(ini imgbook/book.ini width_mm) == 100"
choice "$out" spread 1000x300 imgbook/pages/003.png images
check "images: ${W}x${H} is 2:3" "$(( (3 * W - 2 * H) * (3 * W - 2 * H) )) <= 9"
s=$(awk -v w="$W" 'BEGIN { print w / 200 }')   # probes as pixels of a 200x300 page
dark "images: page1.png first" imgbook/pages/001.png "$(sc 100 "$s")" "$(sc 175 "$s")"
light "images: page2.jpg second (blank)" imgbook/pages/002.png "$(sc 100 "$s")" "$(sc 175 "$s")"
dark "images: page10.png third" imgbook/pages/003.png "$(sc 150 "$s")" "$(sc 260 "$s")"
loads imgbook

# --- bad input: exit 2, one line on stderr naming the thing, no folder left behind.
expect_fail() {  # expect_fail DESCRIPTION PATTERN OUT ARGS...
  local what=$1 pattern=$2 dir=$3; shift 3
  local err rc existed=0
  [ -e "$dir" ] && existed=1
  err=$(pack "$@" --out "$dir" 2>&1 >/dev/null); rc=$?
  if [ "$rc" -eq 2 ] && [ "$(printf '%s\n' "$err" | grep -c .)" -eq 1 ] && printf '%s' "$err" | grep -Eq -- "$pattern"; then
    echo "ok   $what: $err"
  else
    echo "FAIL $what: exit $rc, stderr: $err"; fails=$((fails + 1))
  fi
  if { [ "$existed" -eq 0 ] && [ -e "$dir" ]; } || ls -d "$dir".partial-* >/dev/null 2>&1; then
    echo "FAIL $what: left $(ls -d "$dir"* | tr '\n' ' ')"; fails=$((fails + 1))
  fi
}
head -c 300 doc.pdf > cut.pdf
printf 'garbage, not a PDF\n' > garbage.pdf
mkdir empty badimgs; cp imgs/page1.png badimgs/a.png; head -c 120 imgs/page10.png > badimgs/b.png
expect_fail "corrupt PDF" "garbage.pdf: poppler cannot read this PDF" x1 --pdf garbage.pdf --display 800x600
expect_fail "truncated PDF" "cut.pdf: poppler cannot read this PDF" x2 --pdf cut.pdf --display 800x600
expect_fail "missing PDF" "nothere.pdf: no such PDF file" x3 --pdf nothere.pdf --display 800x600
expect_fail "empty folder" "empty: no PNG or JPEG images" x4 --images empty --display 800x600
expect_fail "truncated image" "badimgs/b.png: .*PNG" x5 --images badimgs --display 800x600
expect_fail "existing output" "pdfbook: already exists" pdfbook --pdf doc.pdf --display 800x600
[ -f pdfbook/book.ini ] || { echo "FAIL an existing book was touched"; fails=$((fails + 1)); }
expect_fail "bad --display" "--display needs WxH" x6 --pdf doc.pdf --display 800
expect_fail "both sources" "one of --pdf or --images" x7 --pdf doc.pdf --images imgs --display 800x600
expect_fail "bad --jobs" "--jobs needs 1..64" x8 --pdf doc.pdf --display 800x600 --jobs 0
# pdftoppm failing mid-book (page 7 of 12, while other runs are in flight), and not installed.
export FAIL_FROM=7
PACK_PATH=$PWD/logbin expect_fail "pdftoppm fails at page 7" \
  "mid.pdf: poppler cannot read this PDF \(pdftoppm exit 1: Syntax Error: fake failure at page" x9 --pdf mid.pdf --display 200x150 --dpi 30
unset FAIL_FROM
bin nobin
PACK_PATH=$PWD/nobin expect_fail "no pdftoppm" "pdftoppm: cannot run it; install poppler-utils" x10 --pdf doc.pdf --display 200x150 --dpi 30
finish

#!/usr/bin/env bash
# Every tool against one table of bad inputs, bad options and failing outputs. The tools come from
# tools/CMakeLists.txt and their inputs, numeric options and output options from their own --help, so a new tool
# gets the sweep for free. For every row: the expected exit status (never a signal, a hang or 0 for garbage),
# exactly one error line naming the culprit, nothing on stdout, no output file left behind.
#
# A row marked KNOWN(owner) is a failure that today's code still has and another branch fixes; it is reported as
# "known failure", not failed. When it starts passing it is reported as "XPASS": remove the mark then.
# E2E_SOURCE_DIR: the repository (default: two folders up); E2E_TOOLS: the tool names (default: tools/CMakeLists.txt).
source "$(dirname "$0")/lib.sh"
SRC=${E2E_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
TOOLS=${E2E_TOOLS:-$(sed -n 's/^pcl_haptic_add_tool(\([a-z_]*\)).*/\1/p' "$SRC/tools/CMakeLists.txt")}
[ -n "$TOOLS" ] || fail "no tools found in $SRC/tools/CMakeLists.txt"
TIMEOUT=60

# ---- The bad inputs (files in $T/in; each row's run happens in a fresh directory that holds nothing else).
I="$T/in"
mkdir -p "$I/a_directory.pcd"
header() {  # header FIELDS SIZE TYPE COUNT POINTS DATA
  printf '# .PCD v0.7\nVERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\nWIDTH %s\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %s\nDATA %s\n' \
    "$1" "$2" "$3" "$4" "$5" "$5" "$6"
}
# A good cloud: 200 points on a 5 cm sphere (fits as a plane, a superquadric, and filters).
{ header "x y z" "4 4 4" "F F F" "1 1 1" 200 ascii
  awk 'BEGIN { for (i = 0; i < 200; i++) { z = 1 - (2 * i + 1) / 200; r = sqrt(1 - z * z); p = i * 2.39996323;
               printf "%.6f %.6f %.6f\n", 0.05 * r * cos(p), 0.05 * r * sin(p), 0.05 * z } }'; } > "$I/good.pcd"
: > "$I/empty.pcd"
printf 'this is not a point cloud\n' > "$I/not_a_pcd.pcd"
{ header "x y z" "4 4 4" "F F F" "1 1 1" 200 binary; head -c 100 /dev/zero; } > "$I/truncated.pcd"
{ header "x y" "4 4" "F F" "1 1" 3 ascii; printf '0 0\n1 0\n0 1\n'; } > "$I/no_z.pcd"
{ header "x y z" "4 4 4" "F F F" "1 1 1" 4 ascii; printf 'nan nan nan\n'; printf 'nan 0 0\n0 nan 0\n0 0 nan\n'; } \
  > "$I/all_nan.pcd"
{ header "x y z" "4 4 4" "F F F" "1 1 1" 1 ascii; printf '0.01 0.02 0.03\n'; } > "$I/one_point.pcd"
{ header "x y z" "4 4 4" "F F F" "1 1 1" 4000000000000 binary; head -c 24 /dev/zero; } > "$I/huge_claim.pcd"
head -c 4096 /dev/urandom > "$I/garbage.pcd"

# ---- The table. Columns: ROW | KNOWN | EXIT | NAMES | ARGS (ARGS for a tool with INPUT: @IN is the input).
# EXIT: 1 or 2, or "0|1" for input a tool may accept by a documented fallback (a filter passes an empty cloud on).
# NAMES: what the error line must name. KNOWN: "-" or the branch whose fix the row waits for.
INPUT_ROWS=(
  "missing file|-|2|missing.pcd|$I/missing.pcd"
  "empty file|-|1|empty.pcd|$I/empty.pcd"
  "directory as input|-|2|a_directory.pcd|$I/a_directory.pcd"
  "not a PCD|pcdread|1|not_a_pcd.pcd|$I/not_a_pcd.pcd"
  "truncated PCD|-|1|truncated.pcd|$I/truncated.pcd"
  "PCD without z|pcdread|1|no_z.pcd|$I/no_z.pcd"
  "all-NaN cloud|-|0|1|all_nan.pcd|$I/all_nan.pcd"
  "one point|-|0|1|one_point.pcd|$I/one_point.pcd"
  "huge header claim|-|1|huge_claim.pcd|$I/huge_claim.pcd"
  "binary garbage|pcdread|1|garbage.pcd|$I/garbage.pcd"
  "empty stdin|-|1|<stdin>|-"
)

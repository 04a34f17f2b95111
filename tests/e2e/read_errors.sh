#!/usr/bin/env bash
# Strict PCD reading, end to end: every tool that reads a cloud refuses a body that does not match its header, with
# exactly one line on stderr naming the input, the line (ASCII) or byte offset (binary) and what was expected --
# nothing of PCL's own before it. A valid cloud, also one PCL padded with zeros, still reads.
source "$(dirname "$0")/lib.sh"

header() {  # header POINTS DATA: an x y z header of 11 lines, so that the first body row is line 12
  printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %s\nHEIGHT 1\n' "$1"
  printf 'VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %s\nDATA %s\n' "$1" "$2"
}
rows='0 0 0\n0.1 0 0\n0 0.1 0\n0.1 0.1 0.001\n0.05 0.05 0\n0.02 0.07 0.001\n'
{ header 6 ascii; printf "$rows"; } > "$T/good.pcd"
pcd_remove_outliers -q --method radius -r 10 -n 0 --encoding binary "$T/good.pcd" "$T/good_bin.pcd"
pcd_remove_outliers -q --method radius -r 10 -n 0 "$T/good.pcd" "$T/good_comp.pcd"

{ header 4 binary; printf "$rows"; } > "$T/ascii_as_binary.pcd"  # 64 bytes of text where 48 of floats belong
{ cat "$T/good_bin.pcd"; printf 'x'; } > "$T/trailing.pcd"
{ cat "$T/good_comp.pcd"; printf 'junk'; } > "$T/comp_junk.pcd"
{ header 6 ascii; printf "$rows" | sed '2s/.*/0.1 0 abc/'; } > "$T/token.pcd"
{ header 6 ascii; printf "$rows" | sed '3s/.*/0 0.1/'; } > "$T/short_row.pcd"
{ header 6 ascii; printf "$rows"; printf '1 1 1\n'; } > "$T/extra_row.pcd"
{ header 6 ascii; printf "$rows" | head -4; } > "$T/few_rows.pcd"
{ header 6 lzma; printf "$rows"; } > "$T/lzma.pcd"
{ header 6 ascii | sed 's/^SIZE 4 4 4$/SIZE 4 4/'; printf "$rows"; } > "$T/bad_header.pcd"
{ printf 'FIELDS x y z finger\nSIZE 4 4 4 1\nTYPE F F F U\nPOINTS 1\nDATA ascii\n0 0 0 300\n'; } > "$T/range.pcd"
head -c 3000000 /dev/zero | tr '\0' 'A' > "$T/garbage.pcd"

# file | what the one error line must say
cases=(
  "ascii_as_binary.pcd|byte offset 181: unexpected data after the binary body (the header's 4 points of 12 bytes end here); the body looks like ASCII text: should the header say DATA ascii?"
  "trailing.pcd|byte offset $(wc -c < "$T/good_bin.pcd"): unexpected data after the binary body (the header's 6 points of 12 bytes end here)"
  "comp_junk.pcd|byte offset $(wc -c < "$T/good_comp.pcd"): unexpected data after the compressed block"
  "token.pcd|line 13: 'abc' is not a number (field 'z')"
  "short_row.pcd|line 14: expected 3 values (x y z), found 2"
  "extra_row.pcd|line 18: more points than the header's POINTS 6"
  "few_rows.pcd|line 16: the input ends after 4 of the header's 6 points"
  "lzma.pcd|line 11: unknown DATA 'lzma' (expected ascii, binary or binary_compressed)"
  "bad_header.pcd|line 4: SIZE has 2 values, FIELDS names 3 fields"
  "range.pcd|line 6: '300' is out of range for field 'finger' (U1: 0 to 255)"
  "garbage.pcd|line 1: unknown header keyword 'AAAAAAAAAA' (not a PCD file?)"
)
tools=("pcd_fit_plane" "pcd_fit_superquadric" "pcd_remove_outliers")
outputs=("" "" "$T/never.pcd")
for case in "${cases[@]}"; do
  file=${case%%|*}
  want=${case#*|}
  for i in "${!tools[@]}"; do
    expect_exit 1 "${tools[$i]}" "$T/$file" ${outputs[$i]}
    expect_contains "$T/stderr" "${tools[$i]}: error: $T/$file: $want"
    [ "$(wc -l < "$T/stderr")" = 1 ] || { cat "$T/stderr" >&2; fail "${tools[$i]} $file: more than one line on stderr"; }
  done
done
[ ! -e "$T/never.pcd" ] || fail "an output was written for bad input"

# A second cloud on stdin (cat a.pcd b.pcd | tool -) is an error in every encoding, not a silent drop.
for f in good.pcd good_bin.pcd good_comp.pcd; do
  expect_exit 1 pcd_fit_plane - < <(cat "$T/$f" "$T/$f")
  expect_contains "$T/stderr" "pcd_fit_plane: error: <stdin>: "
  expect_contains "$T/stderr" "a second cloud starts here"
  [ "$(wc -l < "$T/stderr")" = 1 ] || fail "$f twice: more than one line on stderr"
done
expect_contains "$T/stderr" "<stdin>: byte offset $(wc -c < "$T/good_comp.pcd"): "

# Valid input still reads, from a file and a pipe, also with the zero padding PCL's PCLPointCloud2 writers add.
{ cat "$T/good_bin.pcd"; head -c 3000 /dev/zero; } > "$T/padded.pcd"
for f in good.pcd good_bin.pcd good_comp.pcd padded.pcd; do
  expect_exit 0 pcd_fit_plane "$T/$f"
  [ "$(json "$T/stdout" .points)" = 6 ] || fail "$f: 6 points"
  expect_exit 0 pcd_fit_plane - < "$T/$f"
  [ "$(json "$T/stdout" .points)" = 6 ] || fail "$f from stdin: 6 points"
  expect_not_contains "$T/stderr" "[pcl::"
done
pass

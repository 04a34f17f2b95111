#!/usr/bin/env bash
# Regenerates the seed corpus in corpus/: tiny valid PCDs in each encoding plus edge cases the reader must handle.
#   tests/fuzz/make-corpus.sh [PATH/TO/pcd_remove_outliers]     (default: build/tools/pcd_remove_outliers)
# The binary and binary_compressed seeds are our own writer's output (converted by pcd_remove_outliers, keeping
# every point); the "_" padding seed is written by hand, as PCL's writer lays it out.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tool=${1:-$here/../../build/tools/pcd_remove_outliers}
out=$here/corpus
rm -rf "$out"; mkdir -p "$out"

header() {  # header FIELDS SIZE TYPE COUNT WIDTH HEIGHT DATA
  printf '# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\n' "$1" "$2" "$3" "$4"
  printf 'WIDTH %s\nHEIGHT %s\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %s\nDATA %s\n' "$5" "$6" $(($5 * $6)) "$7"
}

{ header "x y z" "4 4 4" "F F F" "1 1 1" 3 1 ascii; printf '0 0 0\n0.001 -0.002 0.5\n1e-3 2.5e1 -3\n'; } > "$out/xyz_ascii.pcd"
{ header "x y z finger time" "4 4 4 1 8" "F F F U F" "1 1 1 1 1" 4 1 ascii
  printf '0.01 0.02 0.03 1 0.5\n0.02 0.02 0.03 2 0.6\nnan 0 0 3 0.7\n0.03 0.01 0.02 4 0.8\n'; } > "$out/fields_ascii.pcd"
{ header "x y z" "4 4 4" "F F F" "1 1 1" 0 1 ascii; } > "$out/empty_ascii.pcd"
{ header "x y z" "4 4 4" "F F F" "1 1 1" 2 2 ascii; printf '0 0 0\n1 0 0\n0 1 0\n1 1 0\n'; } > "$out/organized_ascii.pcd"
{ header "x y z normal" "4 4 4 4" "F F F F" "1 1 1 3" 2 1 ascii; printf '0 0 0 0 0 1\n1 2 3 0 1 0\n'; } > "$out/count3_ascii.pcd"
{ header "x y z rgb" "4 4 4 4" "F F F U" "1 1 1 1" 2 1 ascii; printf '0 0 0 4278190335\n1 1 1 16777215\n'; } > "$out/rgb_ascii.pcd"
{ header "i8 u8 i16 u16 x y z i32 u32 f64" "1 1 2 2 4 4 4 4 4 8" "I U I U F F F I U F" "1 1 1 1 1 1 1 1 1 1" 2 1 ascii
  printf -- '-128 255 -32768 65535 1 2 3 -2147483648 4294967295 1e300\n0 0 0 0 inf -inf nan 0 0 -0\n'; } > "$out/types_ascii.pcd"
# Older header: no VERSION, no VIEWPOINT; CRLF line ends.
printf 'FIELDS x y z\r\nSIZE 4 4 4\r\nTYPE F F F\r\nCOUNT 1 1 1\r\nWIDTH 2\r\nHEIGHT 1\r\nPOINTS 2\r\nDATA ascii\r\n1 2 3\r\n4 5 6\r\n' \
  > "$out/old_crlf_ascii.pcd"
# Binary with PCL's "_" padding field (PointXYZ as PCL writes it): 1.0f = 00 00 80 3f, 2.0f = 00 00 00 40.
{ header "x y z _" "4 4 4 1" "F F F U" "1 1 1 4" 2 1 binary
  printf '\x00\x00\x80\x3f\x00\x00\x00\x40\x00\x00\x80\x3f\x00\x00\x00\x00'
  printf '\x00\x00\x00\x40\x00\x00\x80\x3f\x00\x00\x00\x40\x00\x00\x00\x00'; } > "$out/padded_binary.pcd"
# Edge cases that must be refused cleanly.
{ header "x y z" "4 4 4" "F F F" "1 1 1" 3 1 ascii; printf '0 0 0\n1 1\n'; } > "$out/short_ascii.pcd"
header "x y z" "4 4 4" "F F F" "1 1 1" 1 1 binary_compressed | head -c -1 > "$out/no_body_compressed.pcd"
printf 'VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n' > "$out/no_z_ascii.pcd"

for name in xyz fields empty organized count3 types; do
  for enc in binary binary_compressed; do
    "$tool" -q --method radius -r 1e9 -n 0 --encoding $enc "$out/${name}_ascii.pcd" -o "$out/${name}_$enc.pcd"
  done
done
ls -l "$out" | awk 'NR > 1 { n++; s += $5 } END { print n " seed files, " s " bytes in corpus/" }'

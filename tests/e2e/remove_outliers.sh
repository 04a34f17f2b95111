#!/usr/bin/env bash
# pcd_remove_outliers end to end: pipes, files, all encodings, extra fields kept, bad input and options.
source "$(dirname "$0")/lib.sh"

cat > "$T/in.pcd" <<PCD
# .PCD v0.7
VERSION 0.7
FIELDS x y z finger time
SIZE 4 4 4 1 8
TYPE F F F U F
COUNT 1 1 1 1 1
WIDTH 12
HEIGHT 1
VIEWPOINT 0 0 0 1 0 0 0
POINTS 12
DATA ascii
0 0 0 1 0.5
0.001 0 0 2 0.6
0 0.001 0 3 0.7
0.001 0.001 0 4 0.8
0 0 0.001 0 0.9
0.001 0 0.001 1 1.0
0 0.001 0.001 2 1.1
0.001 0.001 0.001 3 1.2
0.0005 0.0005 0.0005 4 1.3
5 5 5 2 9.9
nan 0 0 1 2.0
0.0005 0 0.0005 1 1.4
PCD

# Pipe in, pipe out, through two instances; the far point and the NaN go, the fields stay.
pcd_remove_outliers --method radius -r 0.003 -n 2 - - < "$T/in.pcd" 2> "$T/err" \
  | pcd_remove_outliers --encoding ascii --method radius -r 0.003 -n 2 - - > "$T/out.pcd"
expect_contains "$T/err" "12 points read, 10 kept, 1 removed as outliers (radius), 1 non-finite dropped"
expect_contains "$T/out.pcd" "FIELDS x y z finger time"
expect_contains "$T/out.pcd" "POINTS 10"
expect_contains "$T/out.pcd" "0.001 0.001 0.001 3 1.2"
expect_not_contains "$T/out.pcd" "9.9"

# Files, every encoding, --removed keeps the dropped point.
for enc in ascii binary binary_compressed; do
  pcd_remove_outliers -q --encoding $enc --method radius -r 0.003 "$T/in.pcd" -o "$T/o_$enc.pcd" --removed "$T/r_$enc.pcd"
  expect_contains "$T/o_$enc.pcd" "DATA $enc"
  pcd_remove_outliers -q --encoding ascii -k 3 "$T/r_$enc.pcd" - > "$T/r_ascii_$enc.pcd"
  expect_contains "$T/r_ascii_$enc.pcd" "5 5 5 2 9.9"
done
cmp "$T/o_binary.pcd" <(pcd_remove_outliers -q --encoding binary --method radius -r 0.003 - - < "$T/o_binary_compressed.pcd")

# Statistical mode on the same cloud also drops the far point.
pcd_remove_outliers -k 4 -s 1.0 --encoding ascii "$T/in.pcd" - 2> "$T/err" > "$T/stat.pcd"
expect_not_contains "$T/stat.pcd" "9.9"

# Bad input: exit 1, one message naming the file; nothing written.
printf 'not a point cloud\n' > "$T/junk.pcd"
expect_exit 1 pcd_remove_outliers "$T/junk.pcd" "$T/never.pcd"
expect_contains "$T/stderr" "junk.pcd"
[ ! -e "$T/never.pcd" ] || fail "an output was written for bad input"
head -c 300 "$T/o_binary.pcd" > "$T/trunc.pcd"
expect_exit 1 pcd_remove_outliers "$T/trunc.pcd" -
expect_contains "$T/stderr" "truncated"
expect_exit 1 pcd_remove_outliers - - < /dev/null
expect_contains "$T/stderr" "<stdin>: is empty"

# Bad options: exit 2.
expect_exit 2 pcd_remove_outliers --no-such-option "$T/in.pcd"
expect_exit 2 pcd_remove_outliers -k banana "$T/in.pcd"
expect_exit 2 pcd_remove_outliers "$T/missing.pcd"
expect_exit 2 pcd_remove_outliers --method radius "$T/in.pcd" -
pcd_remove_outliers --help > "$T/help"
expect_contains "$T/help" "Example:"
expect_contains "$T/help" "--stddev"
pass

#!/usr/bin/env bash
# pcd_fit_superquadric end to end: clouds from pcd_sample_superquadric through pipes and files, the JSON fields,
# determinism per seed, the support plane, the outputs (surface, mesh, inliers/outliers, "-"), bad input and options.
source "$(dirname "$0")/lib.sh"
F=pcd_fit_superquadric
S=pcd_sample_superquadric

# A known box-like shape in millimetres-sized metres, 2 % noise and 20 % outliers, piped in.
$S --size 0.04,0.03,0.06 --epsilon 0.2,0.2 --quaternion 0.9,0.1,0.3,0.2 --center 0.5,-0.2,0.8 --seed 4 -n 300 \
  --noise-rel 0.02 --outliers 0.2 -q -o "$T/box.pcd" > /dev/null
$F "$T/box.pcd" > "$T/fit.json" 2> "$T/err"
expect_contains "$T/err" "360 points: box"
[ "$(json "$T/fit.json" '.model.class')" = box ] || fail "class"
[ "$(json "$T/fit.json" '.points')" = 360 ] || fail "points"
[ "$(json "$T/fit.json" '.model.rotation | map(length) | join(",")')" = "3,3,3" ] || fail "rotation is not 3x3"
for f in a epsilon taper center rotation; do json "$T/fit.json" ".stddev.$f | length" > /dev/null; done
inliers=$(json "$T/fit.json" '.inliers')
[ "$inliers" -ge 280 ] && [ "$inliers" -le 320 ] || fail "inliers $inliers (300 surface points + 60 outliers)"
near "$(json "$T/fit.json" '.model.center[0]')" 0.5 0.003
near "$(json "$T/fit.json" '.model.center[2]')" 0.8 0.003
# The sizes, in any axis order.
sizes=$(json "$T/fit.json" '.model.a | sort | map(tostring) | join(" ")')
read -r s1 s2 s3 <<< "$sizes"
near "$s1" 0.03 0.002; near "$s2" 0.04 0.002; near "$s3" 0.06 0.002
json "$T/fit.json" '.rms' > /dev/null
json "$T/fit.json" '.fit_ms' > /dev/null
# rotation columns are unit vectors (the model axes in the cloud frame)
near "$(json "$T/fit.json" '[.model.rotation[][0] | . * .] | add')" 1 1e-6

# Through a pipe; the same seed gives the same JSON (apart from the timing).
$S --size 0.04,0.03,0.06 --epsilon 0.2,0.2 --quaternion 0.9,0.1,0.3,0.2 --center 0.5,-0.2,0.8 --seed 4 -n 300 \
  --noise-rel 0.02 --outliers 0.2 -q -o - | $F -q - > "$T/pipe.json"
diff <(jq 'del(.fit_ms, .input)' "$T/fit.json") <(jq 'del(.fit_ms, .input)' "$T/pipe.json") || fail "pipe != file"

# Outputs: surface (>= 10000 points), mesh, inliers + outliers partition the input.
$F -q "$T/box.pcd" --surface "$T/surface.pcd" --mesh "$T/fit.vtk" --inliers "$T/in.pcd" --outliers "$T/out.pcd" \
  --encoding ascii --json "$T/out.json" > "$T/stdout"
[ ! -s "$T/stdout" ] || fail "--json FILE: nothing on stdout"
expect_contains "$T/surface.pcd" "POINTS 20000"
expect_contains "$T/fit.vtk" "POLYGONS"
n_in=$(awk '/^POINTS/ {print $2}' "$T/in.pcd"); n_out=$(awk '/^POINTS/ {print $2}' "$T/out.pcd")
[ "$n_in" = "$(json "$T/out.json" '.inliers')" ] || fail "inlier file count"
[ $((n_in + n_out)) = 360 ] || fail "inliers + outliers != points"
expect_contains "$T/in.pcd" "FIELDS x y z label"   # all input fields kept
# Outliers are mostly the generated ones (label 1).
[ "$(awk '/^DATA/ {d = 1; next} d && $4 == 1' "$T/out.pcd" | wc -l)" -ge 30 ] || fail "outliers are not the labelled ones"
$F -q "$T/box.pcd" --inliers - --encoding ascii > "$T/in_stdout.pcd" 2> "$T/json_err"
expect_contains "$T/in_stdout.pcd" "POINTS $n_in"
# The JSON never goes to stderr (docs/tools.md): with a cloud on stdout, only to --json FILE.
expect_not_contains "$T/json_err" '"model"'
$F -q "$T/box.pcd" --inliers - --json "$T/with_cloud.json" > /dev/null
jq -e '.model.class' "$T/with_cloud.json" > /dev/null || fail "--json FILE with a cloud on stdout"
$F -q "$T/box.pcd" --surface - --surface-points 12000 --mesh "$T/fit.ply" > "$T/s.pcd" 2> /dev/null
expect_contains "$T/s.pcd" "POINTS 12000"
[ -s "$T/fit.ply" ] || fail "no ply mesh"

# Support plane: an upright cylinder on a table at z = 0.7 with the bottom 25 % never touched.
$S --size 0.03,0.03,0.05 --epsilon 0.1,1 --center 0,0,0.75 --seed 2 -n 300 --view bottom-cut --noise-rel 0.01 \
  -q -o "$T/cyl.pcd" > /dev/null
$F -q "$T/cyl.pcd" --support-plane 0,0,1,-0.7 --no-taper > "$T/cyl.json"
[ "$(json "$T/cyl.json" '.model.class')" = cylinder ] || fail "cylinder class"
near "$(json "$T/cyl.json" '.model.center[2] - .model.a[2]')" 0.7 1e-6   # stands on the table
near "$(json "$T/cyl.json" '.model.rotation[2][2]')" 1 1e-9               # model z along the normal
near "$(json "$T/cyl.json" '.model.taper[0]')" 0 0
near "$(json "$T/cyl.json" '.model.a[2]')" 0.05 0.002
$F -q "$T/cyl.pcd" --support-plane 0,0,1,-0.7 --float > "$T/float.json"
awk -v z="$(json "$T/float.json" '.model.center[2] - .model.a[2]')" 'BEGIN { exit !(z >= 0.7 - 1e-9) }' \
  || fail "--float: the model reaches below the table"

# Bad input: exit 1 with a message naming the file and the problem.
printf 'not a point cloud\n' > "$T/junk.pcd"
expect_exit 1 $F "$T/junk.pcd"
expect_contains "$T/stderr" "junk.pcd"
expect_exit 1 $F - < /dev/null
expect_contains "$T/stderr" "empty"
printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 5\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 5\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n' > "$T/few.pcd"
expect_exit 1 $F "$T/few.pcd"
expect_contains "$T/stderr" "at least 20 points"
{ printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 50\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 50\nDATA ascii\n'
  for i in $(seq 1 50); do echo "$i $((2 * i)) $((3 * i))"; done; } > "$T/line.pcd"
expect_exit 1 $F "$T/line.pcd"
expect_contains "$T/stderr" "collinear"
{ printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 50\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 50\nDATA ascii\n'
  for i in $(seq 1 50); do echo "$((i % 7)) $((i % 5)) 2"; done; } > "$T/flat.pcd"
expect_exit 1 $F "$T/flat.pcd"
expect_contains "$T/stderr" "coplanar"
{ printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 30\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 30\nDATA ascii\n'
  for i in $(seq 1 30); do echo "nan nan nan"; done; } > "$T/nan.pcd"
expect_exit 1 $F "$T/nan.pcd"
expect_contains "$T/stderr" "30 non-finite points skipped"
# NaNs among good points are skipped and counted.
pcd_sample_superquadric --random --seed 1 -n 100 -q --encoding ascii -o - | sed 's/^\(POINTS\|WIDTH\) 100/\1 101/' \
  > "$T/withnan.pcd"; echo "nan 0 0 0" >> "$T/withnan.pcd"
$F -q "$T/withnan.pcd" > "$T/withnan.json"
[ "$(json "$T/withnan.json" '.non_finite')" = 1 ] || fail "non_finite count"
[ "$(json "$T/withnan.json" '.points')" = 100 ] || fail "points without the NaN"

# Bad options: exit 2.
expect_exit 2 $F --no-such-option "$T/box.pcd"
expect_exit 2 $F "$T/missing.pcd"
expect_exit 2 $F --threshold -1 "$T/box.pcd"
expect_exit 2 $F --support-plane 0,0,1 "$T/box.pcd"
expect_exit 2 $F --support-plane 0,0,0,1 "$T/box.pcd"
expect_exit 2 $F --float "$T/box.pcd"
expect_exit 2 $F --mesh "$T/fit.obj" "$T/box.pcd"
expect_exit 2 $F --inliers - --outliers - "$T/box.pcd"
expect_exit 2 $F --surface "$T/s.pcd" --surface-points 100 "$T/box.pcd"
$F --help > "$T/help"
expect_contains "$T/help" "Example:"
expect_contains "$T/help" "--support-plane"
expect_contains "$T/help" "--no-taper"
pass

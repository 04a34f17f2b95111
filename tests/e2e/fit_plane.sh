#!/usr/bin/env bash
# pcd_sample_contour + pcd_fit_plane end to end: pipes, JSON fields, exact noise-free recovery of the paper's shapes,
# robust mode, coloured and projected clouds, determinism, bad input and bad options.
source "$(dirname "$0")/lib.sh"

# Noise-free circle through a pipe: the plane and the radius are exact, sigma is 0.
pcd_sample_contour --shape circle --random-pose --seed 4 - 2> "$T/err" | pcd_fit_plane --contour circle - > "$T/c.json" 2>> "$T/err"
expect_contains "$T/err" "245 points of a 160 mm circle"
expect_contains "$T/err" "circle: radius 80.00 mm"
[ "$(json "$T/c.json" .tool)" = pcd_fit_plane ] || fail "tool name"
[ "$(json "$T/c.json" .units)" = m ] || fail "units"
[ "$(json "$T/c.json" .input)" = "<stdin>" ] || fail "input name"
[ "$(json "$T/c.json" .points)" = 245 ] || fail "points"
[ "$(json "$T/c.json" .inliers)" = 245 ] || fail "inliers"
near "$(json "$T/c.json" .sigma)" 0 1e-6
near "$(json "$T/c.json" .contour.radius)" 0.08 1e-5
near "$(json "$T/c.json" '.normal | map(. * .) | add')" 1 1e-9
near "$(json "$T/c.json" '.eigenvalues[0]')" 0 1e-10
near "$(json "$T/c.json" .flatness)" 1 1e-6
for key in d centroid min_distance max_distance coefficients u_axis v_axis; do json "$T/c.json" ".$key" > /dev/null; done
# The truth the generator reports on stdout (cloud to a file) matches the fitted plane (up to the normal's sign).
pcd_sample_contour --shape circle --random-pose --seed 4 "$T/c.pcd" > "$T/c_truth.json"
near "$(json "$T/c_truth.json" .radius)" 0.08 1e-12
n_dot=$(jq -n --slurpfile a "$T/c.json" --slurpfile b "$T/c_truth.json" '[range(3) as $i | $a[0].normal[$i] * $b[0].normal[$i]] | add | fabs')
near "$n_dot" 1 1e-6
d_abs=$(jq -n --slurpfile a "$T/c.json" --slurpfile b "$T/c_truth.json" '($a[0].d | fabs) - ($b[0].d | fabs)')
near "$d_abs" 0 1e-6

# Triangle and grid: side lengths, angles, pitch exact on noise-free clouds.
pcd_sample_contour -q --shape triangle --normal 0.3,-0.2,-1 --center 0.1,0.2,0.6 --angle 25 - \
  | pcd_fit_plane -q --contour polygon --sides 3 - > "$T/t.json"
near "$(json "$T/t.json" '.contour.side_lengths | min')" 0.16 1e-5
near "$(json "$T/t.json" '.contour.side_lengths | max')" 0.178885 1e-5
near "$(json "$T/t.json" '.contour.interior_angles_deg | min')" 53.1301 1e-3
near "$(json "$T/t.json" '.contour.interior_angles_deg | add')" 180 1e-6
[ "$(json "$T/t.json" '.contour.vertices | length')" = 3 ] || fail "3 vertices"
pcd_sample_contour -q --shape grid --cells 2,4 --random-pose --seed 2 - | pcd_fit_plane -q --contour grid --cells 2,4 - > "$T/g.json"
near "$(json "$T/g.json" '.contour.pitch[0]')" 0.08 1e-5
near "$(json "$T/g.json" '.contour.pitch[1]')" 0.04 1e-5
near "$(json "$T/g.json" '.contour.angle_deg')" 90 1e-3

# Paper-like noise with 10 % outliers: --ransac rejects them, sigma is the noise, the radius within 2 %.
pcd_sample_contour -q --shape circle --plane-noise 0.00537 --in-plane-noise 0.0027 --outliers 0.1 --random-pose --seed 9 "$T/noisy.pcd" > /dev/null
pcd_fit_plane -q --ransac 0.016 --contour circle "$T/noisy.pcd" > "$T/r.json"
[ "$(json "$T/r.json" .outliers)" -gt 15 ] || fail "RANSAC rejected too few outliers"
[ "$(json "$T/r.json" .ransac_distance)" = 0.016 ] || fail "ransac_distance"
near "$(json "$T/r.json" .sigma)" 0.00537 0.001
near "$(json "$T/r.json" .contour.radius)" 0.08 0.0016
pcd_fit_plane -q "$T/noisy.pcd" > "$T/plain.json"
[ "$(jq -r .ransac_distance "$T/plain.json")" = null ] || fail "no ransac: null distance"
awk -v a="$(json "$T/plain.json" .sigma)" 'BEGIN { exit !(a > 0.01) }' || fail "the outliers should inflate the plain sigma"

# Coloured (Fig. 5) and projected clouds keep every point and field.
pcd_fit_plane -q --ransac 0.016 --colored "$T/col.pcd" --projected "$T/proj.pcd" --encoding ascii "$T/noisy.pcd" > /dev/null
expect_contains "$T/col.pcd" "FIELDS x y z label rgb"
expect_contains "$T/col.pcd" "POINTS 270"   # 245 circle points + 25 outliers added
expect_contains "$T/proj.pcd" "POINTS 270"
grep -q "^FIELDS.* u v" "$T/proj.pcd" || grep -q "^FIELDS u v" "$T/proj.pcd" || fail "u v fields missing"
# Projected points lie in the plane: refitting them gives sigma 0.
pcd_fit_plane -q "$T/proj.pcd" > "$T/p.json"
near "$(json "$T/p.json" .sigma)" 0 1e-6

# Deterministic given --seed; a different seed gives a different cloud.
cmp <(pcd_sample_contour -q --seed 3 --plane-noise 0.005 --outliers 0.1 -) <(pcd_sample_contour -q --seed 3 --plane-noise 0.005 --outliers 0.1 -)
! cmp -s <(pcd_sample_contour -q --seed 3 --plane-noise 0.005 -) <(pcd_sample_contour -q --seed 4 --plane-noise 0.005 -) || fail "seed ignored"
pcd_sample_contour -q --shape triangle --points 100 --outliers 0.2 --truth "$T/truth.json" --encoding ascii - > "$T/labels.pcd"
[ "$(tail -n 120 "$T/labels.pcd" | grep -c ' 1$')" = 20 ] || fail "20 outliers (added to the 100 points) labelled 1"
[ "$(json "$T/truth.json" .outliers)" = 20 ] || fail "truth outliers"

# Scale invariance: the same triangle in millimetres gives the same figures x 1000 (the defaults scale with sigma).
pcd_sample_contour -q --shape triangle --size 160 --center 0,0,500 --plane-noise 5 --in-plane-noise 2.5 --seed 3 - \
  | pcd_fit_plane -q --contour polygon - > "$T/mm.json"
pcd_sample_contour -q --shape triangle --plane-noise 0.005 --in-plane-noise 0.0025 --seed 3 - \
  | pcd_fit_plane -q --contour polygon - > "$T/m.json"
near "$(json "$T/mm.json" .sigma)" "$(json "$T/m.json" '.sigma * 1000')" 1e-3
near "$(json "$T/mm.json" '.contour.side_lengths | add')" "$(json "$T/m.json" '.contour.side_lengths | add * 1000')" 0.05

# Bad input: exit 1 with the file named.
cat > "$T/line.pcd" <<PCD
# .PCD v0.7
VERSION 0.7
FIELDS x y z
SIZE 4 4 4
TYPE F F F
COUNT 1 1 1
WIDTH 4
HEIGHT 1
VIEWPOINT 0 0 0 1 0 0 0
POINTS 4
DATA ascii
0 0 1
0.1 0.1 1
0.2 0.2 1
nan 0 0
PCD
expect_exit 1 pcd_fit_plane "$T/line.pcd"
expect_contains "$T/stderr" "line.pcd"
expect_contains "$T/stderr" "collinear"
expect_contains "$T/stderr" "1 non-finite points dropped"
head -n 11 "$T/line.pcd" | sed 's/POINTS 4/POINTS 2/; s/WIDTH 4/WIDTH 2/' > "$T/two.pcd"
printf '0 0 1\n1 0 1\n' >> "$T/two.pcd"
expect_exit 1 pcd_fit_plane "$T/two.pcd"
expect_contains "$T/stderr" "at least 3 points"
{ head -n 11 "$T/line.pcd" | sed 's/POINTS 4/POINTS 2/; s/WIDTH 4/WIDTH 2/'; printf 'nan 0 0\n0 nan 1\n'; } > "$T/nan.pcd"
expect_exit 1 pcd_fit_plane "$T/nan.pcd"
expect_contains "$T/stderr" "nan.pcd: a plane needs at least 3 points, got 0"
expect_exit 1 pcd_fit_plane - < /dev/null
expect_contains "$T/stderr" "<stdin>: is empty"
pcd_sample_contour -q --shape circle - > "$T/circle.pcd"
expect_exit 1 pcd_fit_plane --contour grid "$T/circle.pcd"
expect_contains "$T/stderr" "circle.pcd: grid:"

# Bad options: exit 2.
expect_exit 2 pcd_fit_plane --ransac -1 "$T/circle.pcd"
expect_exit 2 pcd_fit_plane --contour hexagon "$T/circle.pcd"
expect_exit 2 pcd_fit_plane --contour polygon --sides 2 "$T/circle.pcd"
expect_exit 2 pcd_fit_plane --cells 3 "$T/circle.pcd"
expect_exit 2 pcd_fit_plane --colored - "$T/circle.pcd"
expect_exit 2 pcd_fit_plane "$T/missing.pcd"
expect_exit 2 pcd_sample_contour --outliers 1.5 -
expect_exit 2 pcd_sample_contour --shape hexagon -
expect_exit 2 pcd_sample_contour --normal 0,0,0 -
expect_exit 2 pcd_sample_contour --plane-noise -1 -
pcd_fit_plane --help > "$T/help"
expect_contains "$T/help" "Example:"
expect_contains "$T/help" "--ransac"
pcd_sample_contour --help > "$T/help2"
expect_contains "$T/help2" "Example:"
pass

#!/usr/bin/env bash
# pcd_sample_superquadric end to end: pipes and files, the truth JSON, determinism per seed, partial views,
# meshes, bad options.
source "$(dirname "$0")/lib.sh"
S=pcd_sample_superquadric

# Pipe: the cloud on stdout (x y z label), through another tool; nothing else on stdout.
$S --random --seed 5 -n 200 --outliers 0.2 --encoding ascii 2> "$T/err" > "$T/pipe.pcd"
expect_contains "$T/pipe.pcd" "FIELDS x y z label"
expect_contains "$T/pipe.pcd" "POINTS 240"
expect_contains "$T/err" "200 surface points + 40 outliers"
[ "$(awk '/^DATA/ {d = 1; next} d && $4 == 1' "$T/pipe.pcd" | wc -l)" = 40 ] || fail "40 outliers labelled 1"
$S --random --seed 5 -n 200 --outliers 0.2 | pcd_remove_outliers -q -k 8 -s 1 - - > "$T/cleaned.pcd"
[ -s "$T/cleaned.pcd" ] || fail "the cloud does not pipe into pcd_remove_outliers"

# A file: the truth JSON on stdout, or instead in --truth FILE (the old name of --json); the same seed gives the
# same bytes, another seed not.
$S --random --seed 5 -n 200 --outliers 0.2 -q -o "$T/a.pcd" > "$T/stdout.json"
$S --random --seed 5 -n 200 --outliers 0.2 -q -o "$T/a.pcd" --truth "$T/truth.json" > "$T/stdout2.json"
cmp "$T/stdout.json" "$T/truth.json" || fail "--truth differs from stdout"
[ ! -s "$T/stdout2.json" ] || fail "--truth FILE: the JSON goes there instead of stdout"
json "$T/truth.json" '.model.a | length' > /dev/null
[ "$(json "$T/truth.json" '.model.rotation | map(length) | join(",")')" = "3,3,3" ] || fail "rotation is not 3x3"
[ "$(json "$T/truth.json" '.support_plane | length')" = 4 ] || fail "support_plane has 4 numbers"
[ "$(json "$T/truth.json" '.points')" = 240 ] || fail "points"
[ "$(json "$T/truth.json" '.outliers')" = 40 ] || fail "outliers"
$S --random --seed 5 -n 200 --outliers 0.2 -q -o "$T/b.pcd" > /dev/null
cmp "$T/a.pcd" "$T/b.pcd" || fail "same seed, different cloud"
$S --random --seed 6 -n 200 --outliers 0.2 -q -o "$T/c.pcd" > "$T/c.json"
! cmp -s "$T/a.pcd" "$T/c.pcd" || fail "another seed, same cloud"
! cmp -s "$T/truth.json" "$T/c.json" || fail "another seed, same shape"

# An explicit shape: parameters echoed; without noise every point lies in the box centre +- a (rotated 90 deg
# about z, so x and y extents swap); upright, so the support plane is z = 3 - 0.3.
$S --size 0.1,0.2,0.3 --epsilon 0.5,1 --center 1,2,3 --rotation 0,0,90 -n 500 --encoding ascii -q \
  -o "$T/box.pcd" > "$T/box.json"
near "$(json "$T/box.json" '.model.a[2]')" 0.3 1e-12
near "$(json "$T/box.json" '.model.rotation[0][1]')" -1 1e-12
near "$(json "$T/box.json" '.model.rotation[1][0]')" 1 1e-12
near "$(json "$T/box.json" '.support_plane[3]')" -2.7 1e-9
awk '/^DATA/ {d = 1; next} d {
  if ($1 < 0.8 - 1e-6 || $1 > 1.2 + 1e-6 || $2 < 1.9 - 1e-6 || $2 > 2.1 + 1e-6 || $3 < 2.7 - 1e-6 || $3 > 3.3 + 1e-6) bad++
} END { exit bad > 0 }' "$T/box.pcd" || fail "points outside the superquadric's box"
$S --size 0.1,0.2,0.3 --quaternion 0.7071068,0,0,0.7071068 -q -o "$T/q.pcd" > "$T/q.json"
near "$(json "$T/q.json" '.model.rotation[1][0]')" 1 1e-6

# Noise relative to the mean size, echoed as sigma in metres.
$S --size 0.1,0.2,0.3 --noise-rel 0.02 -q -o "$T/n.pcd" > "$T/n.json"
near "$(json "$T/n.json" '.noise_sigma')" 0.004 1e-12

# Partial views: the bottom cut leaves no point below cut_height; the seed view keeps -n points.
$S --random --upright --seed 2 --view bottom-cut --cut 0.25 -n 400 --encoding ascii -q -o "$T/cut.pcd" > "$T/cut.json"
CUT=$(json "$T/cut.json" '.cut_height')
awk -v cut="$CUT" '/^DATA/ {d = 1; next} d && $3 < cut - 1e-6 {bad++} END {exit bad > 0}' "$T/cut.pcd" \
  || fail "points below the cut"
near "$(json "$T/cut.json" '.support_plane[3] - .model.a[2]')" 0 1e-9
$S --random --seed 2 --view seed --keep 0.5 -n 123 -q -o "$T/seed.pcd" > "$T/seed.json"
[ "$(json "$T/seed.json" '.points')" = 123 ] || fail "seed view count"
json "$T/seed.json" '.seed_point | length' > /dev/null

# Meshes of the true surface.
$S --random --seed 3 -q -o "$T/m.pcd" --mesh "$T/m.vtk" --mesh-resolution 8 > /dev/null
expect_contains "$T/m.vtk" "POINTS 386"
expect_contains "$T/m.vtk" "POLYGONS 768"
$S --random --seed 3 -q -o "$T/m.pcd" --mesh "$T/m.ply" --mesh-half > /dev/null
[ -s "$T/m.ply" ] || fail "no PLY mesh"

# Runtime failures: exit 1, naming the file; nothing half-written.
expect_exit 1 $S -o "$T/no/such/dir/x.pcd"
expect_contains "$T/stderr" "x.pcd"
expect_exit 1 $S -o "$T/ok.pcd" --mesh "$T/no/such/dir/x.vtk"
expect_contains "$T/stderr" "x.vtk"

# Bad options: exit 2, nothing written.
expect_exit 2 $S --size 1,2
expect_exit 2 $S --size 1,banana,3
expect_exit 2 $S --epsilon 3,1
expect_exit 2 $S --taper 2,0
expect_exit 2 $S --random --size 1,1,1
expect_exit 2 $S --upright
expect_exit 2 $S --noise 0.1 --noise-rel 0.1
expect_exit 2 $S --keep 0.5
expect_exit 2 $S --view seed --keep 0
expect_exit 2 $S --view bottom-cut --cut 1
expect_exit 2 $S -n 0
expect_exit 2 $S --quaternion 0,0,0,0
expect_exit 2 $S -o "$T/never.pcd" --mesh "$T/never.obj"
expect_exit 2 $S --truth -
[ ! -e "$T/never.pcd" ] || fail "an output was written for bad options"
$S --help > "$T/help"
expect_contains "$T/help" "Example:"
expect_contains "$T/help" "| pcd_fit_superquadric"
expect_contains "$T/help" "--noise-rel"
pass

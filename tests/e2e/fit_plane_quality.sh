#!/usr/bin/env bash
# pcd_fit_plane's quality verdict (issue 9): "quality": {"ok", "reasons"} for the plane and its contour, one warning
# per reason on stderr.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/quality_clouds.sh"
P=pcd_fit_plane
C=pcd_sample_contour

reasons_of() { jq -er '.quality.reasons[]' "$1"; }
expect_ok() {
  [ "$(jq -r '.quality.ok' "$1")" = true ] || { reasons_of "$1" >&2; fail "$1: a good fit is flagged"; }
  [ "$(jq -r '.quality | keys | join(",")' "$1")" = "ok,reasons" ] || fail "quality has other keys than ok, reasons"
}
expect_flagged() {
  [ "$(jq -r '.quality.ok' "$1")" = false ] || fail "$1: quality.ok should be false"
  reasons_of "$1" | grep -qF -- "$3" || { reasons_of "$1" >&2; fail "$1: no reason with '$3'"; }
  expect_contains "$2" "warning: fit not to be trusted: $(reasons_of "$1" | grep -F -m1 -- "$3")"
}

# The paper's shapes at its noise, each with its own contour: ok, no warning.
$C --shape circle --plane-noise 0.0054 --in-plane-noise 0.0027 --outliers 0.05 --seed 7 -o "$T/circle.pcd" > /dev/null
$C --shape triangle --plane-noise 0.006 --in-plane-noise 0.003 --outliers 0.1 --random-pose --seed 3 \
  -o "$T/triangle.pcd" > /dev/null
$C --shape grid --plane-noise 0.006 --in-plane-noise 0.003 --outliers 0.1 --seed 2 -o "$T/grid.pcd" > /dev/null
$P "$T/circle.pcd" > "$T/plane.json" 2> "$T/err"
expect_ok "$T/plane.json"
expect_not_contains "$T/err" "warning"
$P "$T/circle.pcd" --ransac 0.02 --contour circle > "$T/c.json" 2> "$T/err"
expect_ok "$T/c.json"
expect_not_contains "$T/err" "warning"
$P "$T/triangle.pcd" --ransac 0.018 --contour polygon --sides 3 > "$T/t.json" 2> "$T/err"
expect_ok "$T/t.json"
$P "$T/grid.pcd" --ransac 0.018 --contour grid > "$T/g.json" 2> "$T/err"
expect_ok "$T/g.json"

# Points that fill a volume have no plane: sigma is a large part of the extent, the normal is ill-defined.
volume_cloud 400 "$T/volume.pcd"
expect_exit 0 $P "$T/volume.pcd"
cp "$T/stdout" "$T/volume.json"
expect_flagged "$T/volume.json" "$T/stderr" "the points are not planar"
expect_flagged "$T/volume.json" "$T/stderr" "flatness"

# RANSAC keeping a minority of the points.
expect_exit 0 $P "$T/volume.pcd" --ransac 0.002
cp "$T/stdout" "$T/few.json"
expect_flagged "$T/few.json" "$T/stderr" "of the points are inliers"

# The wrong contour: a circle through a triangle's contacts.
expect_exit 0 $P "$T/triangle.pcd" --ransac 0.018 --contour circle
cp "$T/stdout" "$T/wrong.json"
expect_flagged "$T/wrong.json" "$T/stderr" "contour rms"

pass

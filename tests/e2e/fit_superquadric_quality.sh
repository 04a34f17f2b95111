#!/usr/bin/env bash
# pcd_fit_superquadric's quality verdict (issue 9): "quality": {"ok", "reasons"} in the JSON, one warning per reason
# on stderr, for the clouds a robust fit used to return with exit 0 and no warning; a fit without enough inliers
# is a runtime failure with no outputs.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/quality_clouds.sh"
F=pcd_fit_superquadric
S=pcd_sample_superquadric

# quality_of JSON: "true" or "false"; reasons_of JSON: the reasons, one per line.
quality_of() { jq -r '.quality.ok' "$1"; }  # (json() uses jq -e, which fails on false)
reasons_of() { jq -er '.quality.reasons[]' "$1"; }
# expect_flagged JSON STDERR TEXT: not ok, a reason containing TEXT, and that reason as a warning on stderr.
expect_flagged() {
  [ "$(quality_of "$1")" = false ] || fail "$1: quality.ok should be false"
  reasons_of "$1" | grep -qF -- "$3" || { reasons_of "$1" >&2; fail "$1: no reason with '$3'"; }
  expect_contains "$2" "warning: fit not to be trusted: $(reasons_of "$1" | grep -F -m1 -- "$3")"
  [ "$(jq '.quality | keys | join(",")' -r "$1")" = "ok,reasons" ] || fail "quality has other keys than ok, reasons"
}

# A good fit: ok, no reasons, no warning.
$S --size 0.04,0.03,0.06 --epsilon 0.2,0.2 --quaternion 0.9,0.1,0.3,0.2 --center 0.5,-0.2,0.8 --seed 4 -n 300 \
  --noise-rel 0.02 --outliers 0.2 -q -o "$T/box.pcd" > /dev/null
$F "$T/box.pcd" > "$T/box.json" 2> "$T/box.err"
[ "$(quality_of "$T/box.json")" = true ] || { reasons_of "$T/box.json" >&2; fail "good fit flagged"; }
[ "$(json "$T/box.json" '.quality.reasons | length')" = 0 ] || fail "good fit has reasons"
expect_not_contains "$T/box.err" "warning"

# A good fit on its support plane (the cylinder of fit_superquadric.sh): ok.
$S --size 0.03,0.03,0.05 --epsilon 0.1,1 --center 0,0,0.75 --seed 2 -n 300 --view bottom-cut --noise-rel 0.01 \
  -q -o "$T/cyl.pcd" > /dev/null
$F -q "$T/cyl.pcd" --support-plane 0,0,1,-0.7 --no-taper > "$T/cyl.json"
[ "$(quality_of "$T/cyl.json")" = true ] || { reasons_of "$T/cyl.json" >&2; fail "cylinder on its table flagged"; }

# A cloud that fills a volume (points uniform in a box): exit 0, but not to be trusted.
volume_cloud 400 "$T/volume.pcd"
expect_exit 0 $F "$T/volume.pcd"
cp "$T/stdout" "$T/volume.json"
expect_flagged "$T/volume.json" "$T/stderr" "inside the model"
expect_flagged "$T/volume.json" "$T/stderr" "of the model's mean semi-axis"

# A 5 cm object with a support plane 1 m below it: the fit became a 1 m wedge reaching down to the plane.
$S --size 0.025,0.025,0.025 --epsilon 0.2,0.2 --center 0,0,0.025 -n 300 --noise-rel 0.02 --seed 1 -q \
  -o "$T/small.pcd" > /dev/null
expect_exit 0 $F "$T/small.pcd" --support-plane 0,0,1,0.975
cp "$T/stdout" "$T/wedge.json"
expect_flagged "$T/wedge.json" "$T/stderr" "support plane 0.978 m from the nearest point"
expect_flagged "$T/wedge.json" "$T/stderr" "times the half-extent of its inliers"

# A whole room scan (organised 640 x 480, sensor at the origin): the model is a box of floor and walls seen from
# inside. The same scan of the box alone (113 203 points) is an object seen from outside: ok. (At 160 x 120 the
# box's three visible faces are fitted by a 40 m wedge, which the model-extent criterion flags: also right.)
# Under the sanitizers these two fits of 10^5 points take minutes each, past the test's time limit: the release
# suite runs them; the sanitizer suite checks the fit's memory safety on the smaller clouds above and below.
if [ -n "${ASAN_OPTIONS:-}" ]; then
  echo "SKIP: room scans (307 200 points) under the sanitizers: too slow there, covered by the release suite"
else
  room_scan "$T/room.pcd"
  expect_exit 0 $F "$T/room.pcd"
  cp "$T/stdout" "$T/room.json"
  [ "$(json "$T/room.json" '.points')" = 307200 ] || fail "room scan points"
  expect_flagged "$T/room.json" "$T/stderr" "turned away from the sensor"
  room_scan "$T/object.pcd" object
  $F -q "$T/object.pcd" > "$T/object.json"
  [ "$(quality_of "$T/object.json")" = true ] || { reasons_of "$T/object.json" >&2; fail "scanned box flagged"; }
fi

# No inliers at the given threshold: a runtime failure, no outputs at all (before: exit 0 and "rms 0").
expect_exit 1 $F "$T/box.pcd" --threshold 1e-9 --mesh "$T/none.vtk" --json "$T/none.json"
expect_contains "$T/stderr" "box.pcd: only 0 of 360 points lie within the inlier threshold"
expect_contains "$T/stderr" "at least 20 inliers"
[ ! -e "$T/none.vtk" ] && [ ! -e "$T/none.json" ] || fail "outputs written for a failed fit"
[ ! -s "$T/stdout" ] || fail "JSON on stdout for a failed fit"

pass

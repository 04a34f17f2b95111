#!/usr/bin/env bash
# The option rules of docs/tools.md, kept by every tool: positional OUTPUT, comma vectors that take one word,
# NaN/inf/unbounded values as usage errors with readable bounds, --help ranges that match the validators, one
# --outliers meaning, -v/--verbose steps with timings, -q silence, the --json rule, named limits.
source "$(dirname "$0")/lib.sh"
cd "$T"
ss=pcd_sample_superquadric sc=pcd_sample_contour ro=pcd_remove_outliers fp=pcd_fit_plane fs=pcd_fit_superquadric

# Fixtures every section uses (made by the samplers, which every version has).
$sc -q -o c.pcd > /dev/null
$ss -q -n 80 -o vs.pcd > /dev/null

# Positional OUTPUT: every tool whose main product is a cloud takes it (the README's second example needed it).
test_positional_output() {
  $ss --random --seed 3 -n 50 -q positional.pcd > /dev/null
  [ -s positional.pcd ] || fail "pcd_sample_superquadric OUTPUT: no file"
  $sc -q c.pcd > /dev/null
  $ro -q c.pcd r.pcd > /dev/null
  [ -s r.pcd ] || fail "pcd_remove_outliers OUTPUT: no file"
}

# A vector option never swallows the positional output.
test_vector_options() {
  expect_exit 0 $sc --center 0,0,0.5 v.pcd
  [ -s v.pcd ] || fail "--center 0,0,0.5 v.pcd: no v.pcd"
  expect_exit 0 $ss --center 0,0,0.5 -n 20 v2.pcd
  [ -s v2.pcd ] || fail "--center 0,0,0.5 v2.pcd: no v2.pcd"
  expect_exit 0 $fp --viewpoint 0,0,1 c.pcd
  expect_exit 0 $sc --normal -1,0,0 --cells 2,2 --shape grid v3.pcd
  expect_exit 2 $sc --center 0,0 v.pcd
  expect_contains stderr "needs 3 comma-separated values"
  expect_exit 2 $sc --center 0,0,nan v.pcd
  expect_exit 2 $fs --support-plane 0,0,1,inf c.pcd
}

# NaN and infinity are usage errors (exit 2) for every number, not runtime failures.
test_non_finite_values() {
  for args in "$ss --noise nan" "$ss --noise-rel inf" "$ss --keep nan --view seed" "$ss --rotation 0,0,nan" \
              "$sc --size nan" "$sc --angle nan" "$sc --plane-noise inf" "$ro -s nan c.pcd" "$ro --method radius -r nan c.pcd" \
              "$fp --ransac nan c.pcd" "$fp --contour-threshold nan --contour circle c.pcd" "$fs --threshold nan c.pcd" \
              "$ss --scale nan --random"; do
    expect_exit 2 $args
    expect_contains stderr "not a finite number"
  done
  # Values that would make the output non-finite are refused, with a readable bound.
  expect_exit 2 $ss --noise 1e40
  expect_contains stderr "1e+06"
  expect_exit 2 $ss --random --scale 1e300
  # Range messages are readable (no 309-digit DBL_MAX).
  expect_exit 2 $ro -s -1 c.pcd
  expect_contains stderr ">= 0"
  [ "$(wc -c < stderr)" -lt 200 ] || fail "range message too long: $(cat stderr)"
}

# --help shows the ranges the validators apply.
test_help_ranges() {
  $ss --help > ss.help
  expect_contains ss.help "(0, 1]"   # --keep rejects 0
  expect_contains ss.help "[0, 1)"   # --cut rejects 1
  expect_not_contains ss.help "[0 - 100]"
  expect_exit 2 $ss --view seed --keep 0
  expect_exit 0 $ss --view seed --keep 1 -n 20 k.pcd
  expect_exit 2 $ss --view bottom-cut --cut 1
  $ro --help > ro.help
  if grep -E -- '--radius.*=0' ro.help; then fail "--radius shows a default its validator forbids"; fi
}

# One --outliers meaning in both samplers: round(F x n) outliers added to the n shape points.
test_outliers_meaning() {
  $sc -q --shape circle -n 100 --outliers 0.2 --encoding ascii so.pcd > so.json
  [ "$(json so.json .points)" = 120 ] || fail "contour sampler: 100 points + 20 outliers"
  [ "$(json so.json .outliers)" = 20 ] || fail "contour sampler: 20 outliers"
  $ss -q -n 100 --outliers 0.2 ssq.pcd > ssq.json
  [ "$(json ssq.json .points)" = 120 ] || fail "superquadric sampler: 100 points + 20 outliers"
  expect_exit 2 $ss --outliers 2
  $sc --help | grep -F -- "--outliers" | grep -qi "added" || fail "contour --help does not say outliers are added"
  $ss --help | grep -F -- "--outliers" | grep -qi "added" || fail "superquadric --help does not say outliers are added"
}

# -v prints each step with a timing; -q prints nothing on success.
test_verbose_quiet() {
  check_verbose() {  # check_verbose STEP... -- TOOL ARGS...
    local steps=()
    while [ "$1" != -- ]; do steps+=("$1"); shift; done; shift
    "$@" -v > /dev/null 2> verbose.err || { cat verbose.err >&2; fail "$* -v failed"; }
    for s in "${steps[@]}"; do
      grep -qE "^$1: $s: .*\([0-9.e+-]+ ms\)$" verbose.err || { cat verbose.err >&2; fail "$1 -v: no '$s' step with a time"; }
    done
    "$@" -q > /dev/null 2> quiet.err || fail "$* -q failed"
    [ ! -s quiet.err ] || { cat quiet.err >&2; fail "$1 -q printed on stderr"; }
  }
  check_verbose sample write -- $ss -n 50 -o vs2.pcd
  check_verbose sample write -- $sc -o vc.pcd
  check_verbose read filter write -- $ro c.pcd -o vr.pcd
  check_verbose read fit contour write -- $fp --contour circle c.pcd
  check_verbose read fit write -- $fs vs.pcd
}

# One JSON vocabulary: non_finite everywhere, input null for the generators, schema 2.
test_json_vocabulary() {
  $ss -q -n 20 -o pos.pcd > pos.json
  [ "$(jq -r .input pos.json)" = null ] || fail "superquadric sampler: input must be null"
  $sc -q c2.pcd > c2.json
  [ "$(jq -r .input c2.json)" = null ] || fail "contour sampler: input must be null"
  [ "$(json c2.json '.schema')" = 2 ] || fail "schema"
  $fp -q c.pcd > fp.json
  json fp.json '.non_finite' > /dev/null
  [ "$(jq 'has("non_finite_dropped")' fp.json)" = false ] || fail "non_finite_dropped is gone"
  $fs -q vs.pcd > fs.json
  json fs.json '.non_finite' > /dev/null
  $ro -q c.pcd r2.pcd > ro.json
  [ "$(json ro.json '.kept + .removed')" = "$(json ro.json '.points')" ] || fail "remove_outliers JSON counts"
  json ro.json '.non_finite' > /dev/null
  # --json FILE everywhere: the JSON goes there, stdout carries nothing; with a cloud on stdout only with --json FILE.
  for t in "$ss -n 30" "$sc" "$ro c.pcd" ; do
    $t -q - --json j.json > cloud.pcd
    json j.json '.tool' > /dev/null
    [ "$(head -c 11 cloud.pcd)" = "# .PCD v0.7" ] || fail "$t: stdout is not the cloud"
    expect_exit 2 $t - --json -
    expect_exit 0 $t -
    if grep -q '^{' stderr; then fail "$t: JSON on stderr"; fi
    [ "$(head -c 11 stdout)" = "# .PCD v0.7" ] || fail "$t -: stdout is not the cloud alone"
  done
  $fp -q c.pcd --json fpj.json > fpj.out
  [ ! -s fpj.out ] || fail "--json FILE: stdout must be empty"
  json fpj.json '.normal' > /dev/null
  $fs -q vs.pcd --inliers - > /dev/null 2> fs.err
  [ ! -s fs.err ] || fail "fit_superquadric: JSON on stderr with a cloud on stdout"
  expect_exit 2 $fs -q vs.pcd --inliers - --json -
}

# Named limits instead of std::bad_alloc (and without the limits, in at most 4 GB, so that a regression fails
# instead of taking the machine's memory: -k 2000000000 took 15 GB).
test_named_limits() {
  # AddressSanitizer reserves terabytes of address space for its shadow at start-up: no ulimit -v under it (its
  # allocator reports an absurd request as an error by itself).
  [ -n "${ASAN_OPTIONS:-}" ] || ulimit -v 4000000
  expect_exit 2 $ss -n 4294967296
  expect_contains stderr "10000000"
  expect_exit 2 $sc -n 4294967296
  expect_exit 2 $sc --shape grid --cells 100000,100000
  expect_exit 2 $ro -k 2000000000 c.pcd
  expect_exit 2 $fs --surface x.pcd --surface-points 4294967296 vs.pcd
}

# Each section runs on its own (a subshell in the work folder), so one report names every rule that is broken.
failed=()
for section in $(declare -F | awk '$3 ~ /^test_/ { print $3 }'); do
  if (cd "$T" && "$section") > "$T/$section.log" 2>&1; then
    echo "ok   $section"
  else
    echo "FAIL $section:"; grep -v '^[ {}]' "$T/$section.log" | tail -n 5 | sed 's/^/       /'
    failed+=("$section")
  fi
done
[ ${#failed[@]} = 0 ] || fail "${failed[*]}"
pass

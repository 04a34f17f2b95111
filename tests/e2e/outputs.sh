#!/usr/bin/env bash
# The output rules of docs/tools.md ("Outputs") for every tool: a failed write to stdout or to a file is exit 1 with
# the real cause; all outputs or none (a later failure leaves no earlier output behind, an existing file is kept);
# no temporary file survives a signal or a pipe closed early; outputs that name one file, an output given twice, an
# empty name, an option without effect are usage errors (exit 2); a symbolic link is written through.
source "$(dirname "$0")/lib.sh"
S=pcd_sample_superquadric
C=pcd_sample_contour
F=pcd_fit_superquadric
P=pcd_fit_plane
R=pcd_remove_outliers
# expect_status CODE cmd...: like expect_exit, but stdout is left to the caller (to redirect it to /dev/full, close it).
expect_status() {
  local want=$1; shift
  local got=0
  "$@" 2> "$T/stderr" || got=$?
  [ "$got" = "$want" ] || { cat "$T/stderr" >&2; fail "'$*' exited $got, expected $want"; }
}
mkdir "$T/w"
cd "$T/w"

$S -q --seed 4 -n 300 --outliers 0.2 -o box.pcd > /dev/null
$C -q --shape circle plane.pcd > /dev/null
ln -s /dev/full full.vtk
ln -s /dev/full full.pcd
mkdir dir.vtk dir.pcd
# No file besides the ones a test expects: no temporary, no partial output.
only_files() {
  local want got
  want=$(printf '%s\n' box.pcd plane.pcd full.vtk full.pcd dir.vtk dir.pcd "$@" | sort)
  got=$(ls -A | sort)
  [ "$want" = "$got" ] || fail "files: expected [$(echo $want)], got [$(echo $got)]"
}

# --- 2. No result lost: stdout and every writer checked ------------------------------------------------------------
# JSON on stdout to a full device or a closed stdout.
for cmd in "$S -q -o s.pcd" "$C -q c.pcd" "$P -q plane.pcd" "$F -q box.pcd"; do
  expect_status 1 $cmd > /dev/full
  expect_contains "$T/stderr" "<stdout>: cannot write: no space left on device"
  expect_status 1 $cmd >&-
  expect_contains "$T/stderr" "<stdout>: standard output is closed"
done
only_files  # the clouds of the runs whose JSON failed were not written either
for tool in $S $C $P $F $R; do
  expect_status 1 $tool --help > /dev/full
  expect_status 1 $tool --version > /dev/full
done
# A cloud on stdout (all three encodings).
for enc in ascii binary binary_compressed; do
  expect_status 1 $R -q --encoding $enc box.pcd - > /dev/full
  expect_contains "$T/stderr" "<stdout>: cannot write: no space left on device"
  expect_not_contains "$T/stderr" "could not encode"
  expect_status 1 $S -q --encoding $enc -o - > /dev/full
done
# A closed stdout does not swallow an output file (it would be descriptor 1), and nothing on stdout is no failure.
$R -q box.pcd kept.pcd --json summary.json >&-
head -c 200 kept.pcd | grep -q "^FIELDS x y z label" || fail "kept.pcd is not the cloud"
rm kept.pcd summary.json

# --mesh onto a directory, or through a link to a full device.
expect_exit 1 $F -q box.pcd --mesh dir.vtk
expect_contains "$T/stderr" "dir.vtk: is a directory"
expect_exit 1 $S -q -o s.pcd --mesh full.vtk
expect_contains "$T/stderr" "full.vtk: cannot write: no space left on device"
expect_exit 1 $F -q box.pcd --surface full.pcd
expect_contains "$T/stderr" "full.pcd: cannot write: no space left on device"
expect_not_contains "$T/stderr" ".tmp"
only_files

# --- 3. All outputs or none ----------------------------------------------------------------------------------------
# A destination that cannot be written is refused before the work, and nothing is written.
expect_exit 1 $F -q box.pcd --surface s.pcd --mesh nodir/m.vtk
expect_contains "$T/stderr" "nodir/m.vtk: no such directory 'nodir'"
expect_exit 1 $R -q box.pcd kept.pcd --removed nodir/r.pcd
expect_exit 1 $S -q -o s.pcd --truth nodir/t.json
expect_exit 1 $S -q -o s.pcd --truth t.json --mesh dir.vtk
expect_exit 1 $P -q plane.pcd --colored c.pcd --projected nodir/p.pcd
expect_exit 1 $C -q c.pcd --truth dir.pcd
only_files
# A failure while writing (the device fills up) removes the outputs written before it, and keeps the old files.
echo previous > s.pcd
expect_exit 1 $F -q box.pcd --surface s.pcd --inliers i.pcd --outliers full.pcd
[ "$(cat s.pcd)" = previous ] || fail "s.pcd was changed by a failed run"
expect_exit 1 $S -q -o s.pcd --truth t.json --mesh full.vtk
[ "$(cat s.pcd)" = previous ] || fail "s.pcd was changed by a failed run"
expect_exit 1 $R -q box.pcd s.pcd --removed full.pcd
[ "$(cat s.pcd)" = previous ] || fail "s.pcd was changed by a failed run"
only_files s.pcd
# stdout failing after a file was written: the file goes too.
expect_status 1 $P -q plane.pcd --colored c.pcd > /dev/full
expect_status 1 $S -q -o - --truth t.json > /dev/full
only_files s.pcd
rm s.pcd

# --- Temporaries and signals ---------------------------------------------------------------------------------------
# A pipe closed early: the tool dies of SIGPIPE (as Unix tools do), and no temporary or partial output stays, in the
# system temp folder either (the ASCII writer used to go through one).
$S -q -n 200000 -o big.pcd > /dev/null
before=$(ls /tmp | grep -c pcl_haptic || true)
mkdir tmp
status=$(set +e; TMPDIR="$T/w/tmp" $R -q --encoding ascii big.pcd --removed r.pcd - | head -c 10 > /dev/null
         echo "${PIPESTATUS[0]}")
[ "$status" = 141 ] || fail "a closed pipe: exit status $status, expected 141 (SIGPIPE)"
status=$(set +e; TMPDIR="$T/w/tmp" $C -q -n 200000 --encoding ascii - | head -c 10 > /dev/null; echo "${PIPESTATUS[0]}")
[ "$status" = 141 ] || fail "a closed pipe: exit status $status, expected 141 (SIGPIPE)"
[ -z "$(ls -A tmp)" ] || fail "files left in TMPDIR: $(ls -A tmp)"
[ "$(ls /tmp | grep -c pcl_haptic || true)" = "$before" ] || fail "temporary files left in /tmp"
rmdir tmp
# SIGPIPE ignored (as some parents do): EPIPE is exit 1 with the cause.
(set +e; trap '' PIPE
 $R -q --encoding ascii big.pcd - 2> err | head -c 10 > /dev/null; echo "${PIPESTATUS[0]}" > status)
[ "$(cat status)" = 1 ] || fail "EPIPE with SIGPIPE ignored: exit $(cat status), expected 1"
expect_contains err "<stdout>: cannot write: broken pipe"
rm status err
only_files big.pcd
# SIGTERM or SIGHUP while an output is being written: its temporary and the outputs done before it are removed. A
# FIFO with no reader holds the tool in the middle of its outputs, after the surface was written to its temporary.
# (SIGINT is ignored by background jobs of a script, so it cannot be sent here; it takes the same handler.)
mkfifo fifo.pcd
for sig in TERM:143 HUP:129; do
  $F -q box.pcd --surface s.pcd --inliers fifo.pcd > /dev/null 2>&1 &
  pid=$!
  for _ in $(seq 100); do ls -A | grep -q '^\.s\.pcd\..*\.tmp$' && break; sleep 0.1; done
  ls -A | grep -q '^\.s\.pcd\..*\.tmp$' || fail "no temporary file for s.pcd while the tool waits"
  kill -"${sig%:*}" $pid
  status=0; wait $pid || status=$?
  [ "$status" = "${sig#*:}" ] || fail "SIG${sig%:*}: exit status $status, expected ${sig#*:}"
  only_files big.pcd fifo.pcd
done
rm fifo.pcd
only_files big.pcd
rm big.pcd

# --- Outputs that contradict each other, no-effect options: usage errors (exit 2) -----------------------------------
$R -q box.pcd a.pcd
expect_exit 2 $R box.pcd a.pcd --removed a.pcd
expect_contains "$T/stderr" "OUTPUT and --removed name the same file: 'a.pcd'"
expect_exit 2 $R box.pcd a.pcd --removed ./a.pcd                # one file, two spellings
expect_exit 2 $R box.pcd "$T/w/a.pcd" --removed a.pcd
ln -s a.pcd link.pcd
expect_exit 2 $R box.pcd link.pcd --removed a.pcd              # through a link
expect_exit 2 $R box.pcd new.pcd --removed ../w/new.pcd        # not there yet
expect_exit 2 $F box.pcd --inliers x.pcd --outliers x.pcd
expect_exit 2 $F box.pcd --json x.vtk --mesh x.vtk
expect_exit 2 $S -o t.pcd --truth t.pcd
expect_exit 2 $C t.pcd --truth t.pcd
expect_exit 2 $P plane.pcd --colored c.pcd --projected c.pcd
expect_status 2 $P plane.pcd --colored a.pcd > a.pcd           # stdout (the JSON) is that file too
expect_exit 2 $F box.pcd --inliers - --outliers -
# The output given twice.
expect_exit 2 $R box.pcd b.pcd -o c.pcd
expect_exit 2 $C b.pcd -o c.pcd
expect_exit 2 $S -o b.pcd -o c.pcd
expect_exit 2 $R box.pcd --removed b.pcd --removed c.pcd -
# Empty names.
expect_exit 2 $R box.pcd --removed ""
expect_exit 2 $R box.pcd -o ""
expect_exit 2 $F box.pcd --mesh ""
expect_exit 2 $S --truth ""
expect_exit 2 $P plane.pcd --colored ""
# Options without effect.
expect_exit 2 $R box.pcd -r 0.01 -
expect_contains "$T/stderr" "--radius: only applies to --method radius"
expect_exit 2 $R box.pcd -k 4 --method radius -r 0.01 -
expect_exit 2 $F box.pcd --surface-points 20000
expect_exit 2 $F box.pcd --mesh-resolution 8
expect_exit 2 $F box.pcd --encoding ascii
expect_exit 2 $S --mesh-half -o t.pcd
expect_exit 2 $P plane.pcd --sides 4
expect_exit 2 $P plane.pcd --contour circle --cells 2,2
expect_exit 2 $P plane.pcd --ransac-iterations 10
expect_exit 2 $C --shape circle --cells 2,2 -
expect_exit 2 $C --random-pose --angle 30 -
[ ! -e b.pcd ] && [ ! -e c.pcd ] && [ ! -e x.pcd ] && [ ! -e x.vtk ] && [ ! -e t.pcd ] && [ ! -e new.pcd ] \
  || fail "a usage error wrote an output"
# Several outputs onto /dev/null are fine (discarding is not a contradiction).
$F -q box.pcd --inliers /dev/null --outliers /dev/null > /dev/null
rm link.pcd a.pcd

# --- Symbolic links are written through, permissions kept ---------------------------------------------------------
echo old > real.pcd
chmod 640 real.pcd
ln -s real.pcd link.pcd
$R -q box.pcd link.pcd
[ -L link.pcd ] || fail "the link was replaced by a file"
head -c 200 real.pcd | grep -q "^FIELDS x y z label" || fail "the link's target was not written"
[ "$(stat -c %a real.pcd)" = 640 ] || fail "permissions of a replaced file: $(stat -c %a real.pcd), expected 640"
ln -s sub/made.pcd dangling.pcd
mkdir sub
$R -q box.pcd dangling.pcd
[ -L dangling.pcd ] && [ -s sub/made.pcd ] || fail "a dangling link's target was not created"
rm -r real.pcd link.pcd dangling.pcd sub

# Round trips through stdout in every encoding: the same bytes as through a file.
for enc in ascii binary binary_compressed; do
  $R -q --encoding $enc box.pcd "file_$enc.pcd"
  $R -q --encoding $enc box.pcd - > "pipe_$enc.pcd"
  cmp "file_$enc.pcd" "pipe_$enc.pcd" || fail "$enc: stdout differs from the file"
  keep_all="--method radius -r 100 -n 0 --encoding ascii"  # a filter that keeps every point: a decoder
  $R -q $keep_all "pipe_$enc.pcd" - | cmp - <($R -q $keep_all file_ascii.pcd -) || fail "$enc does not read back"
done
rm file_*.pcd pipe_*.pcd

# Permission denied names the cause (root may write anywhere: not testable as root).
if [ "$(id -u)" != 0 ]; then
  mkdir ro && chmod 555 ro
  expect_exit 1 $R -q box.pcd ro/x.pcd
  expect_contains "$T/stderr" "ro/x.pcd: permission denied"
  chmod 755 ro && rmdir ro
fi
only_files
pass

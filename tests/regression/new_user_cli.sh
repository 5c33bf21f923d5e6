#!/usr/bin/env bash
# What a new user runs into, end to end (docs/conventions.md: Command line, Estimators, Realization
# suites; docs/cross-spectra.md): shape sets of a cross-spectrum file, outputs that cannot be
# written, --box and --length-unit against the header and the positions, what the log says about
# shot noise and where warnings go, a text table's column count, and a suite folder that grows or is
# refused. Refusals: one `bispec:` line naming the file or flag, exit non-zero, nothing written.
# Usage: bash new_user_cli.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

"$bispec" example --particles 16 --box 200 --seed 1 --output snap --quiet
"$bispec" example --particles 16 --box 200 --seed 2 --output other --quiet
# A perfect 8^3 lattice in a 100 Mpc/h box as a text catalogue (far less noisy than Poisson), and a
# table of 5 columns.
awk 'BEGIN { for (i = 0; i < 8; i++) for (j = 0; j < 8; j++) for (k = 0; k < 8; k++) print 12.5 * i, 12.5 * j, 12.5 * k }' \
  > lattice.txt
printf '1 2 3 4 5\n6 7 8 9 10\n' > five.txt

# --- bispec shapes on a measurement of two inputs: choose a combination or be refused.
if run plain measure --input snap.hdf5 --input2 other.hdf5 --ngrid 16 --combinations AAB,ABB --output cross.h5 \
     --quiet; then
  check_command plain "shapes: cross-spectrum file without --combination" "cross.h5: holds the bispectra" \
    shapes --input cross.h5
  check_command plain "shapes: a combination the file lacks" "--combination" shapes --input cross.h5 --combination BBB
  run plain measure --input snap.hdf5 --ngrid 16 --output one.h5 --quiet
  check_command plain "shapes: --combination on a file of one input" "--combination" \
    shapes --input one.h5 --combination AAB
  rm -f one.h5
  if run plain shapes --input cross.h5 --combination AAB; then
    rows=$(grep -vc '^#' cross.AAB.equilateral.txt)
    if [ "$rows" -gt 0 ] && grep -q 'bispectrum_AAB' cross.AAB.equilateral.txt; then
      pass "shapes --combination AAB: cross.AAB.equilateral.txt with $rows rows of bispectrum_AAB"
    else
      fail "shapes --combination AAB: $rows rows in cross.AAB.equilateral.txt"
    fi
    rm -f cross.AAB.*.txt
  else
    fail "shapes --combination AAB: $(cat "$work/logs/stderr")"
  fi
  rm -f cross.h5
else
  fail "measure of two inputs: $(cat "$work/logs/stderr")"
fi

# --- Outputs that cannot be written, found before any work and named as the user wrote them.
# /proc takes no new files, even from root (whom permission bits do not stop).
check plain "measure: output folder takes no files" "/proc/bk.h5: cannot be written" \
  --input snap.hdf5 --ngrid 16 --output /proc/bk.h5
check 2 "measure: output folder takes no files" "/proc/bk.h5: cannot be written" \
  --input snap.hdf5 --ngrid 16 --output /proc/bk.h5
check plain "measure: output folder is a file" "lattice.txt/bk.h5: cannot be written: 'lattice.txt' is not a folder" \
  --input snap.hdf5 --ngrid 16 --output lattice.txt/bk.h5
# Before the members are read: a missing member is not what is reported.
check_command plain "fisher: output folder takes no files" "/proc/f.txt: cannot be written" \
  fisher --output /proc/f no_such_member.h5
check_command plain "shapes: output folder takes no files" "/proc/s.equilateral.txt: cannot be written" \
  shapes --input snap.hdf5 --output /proc/s
check_command plain "evolve: output folder takes no files" "/proc/e_z0.hdf5: cannot be written" \
  evolve --input snap.hdf5 --output /proc/e --redshifts 0
if [ "$(id -u)" -ne 0 ]; then
  mkdir locked && chmod 555 locked
  check plain "measure: read-only output folder" "locked/bk.h5: cannot be written" \
    --input snap.hdf5 --ngrid 16 --output locked/bk.h5
  check_command plain "fisher: read-only output folder" "locked/f.txt: cannot be written" \
    fisher --output locked/f no_such_member.h5
  chmod 755 locked && rmdir locked
fi

# --- --box and --length-unit against the header, and positions outside the box they give.
check plain "--box contradicting Header/BoxSize" "--box" --input snap.hdf5 --ngrid 16 --box 200000 --output box.h5
check 2 "--box contradicting Header/BoxSize" "--box" --input snap.hdf5 --ngrid 16 --box 200000 --output box2.h5
check plain "--length-unit contradicting UnitLength_in_cm" "--length-unit" \
  --input snap.hdf5 --ngrid 16 --length-unit kpc --output unit.h5
check plain "positions outside --box" "outside the box [0, 50)" \
  --input lattice.txt --box 50 --ngrid 16 --output outside.h5
check 2 "positions outside --box" "outside the box [0, 50)" \
  --input lattice.txt --box 50 --ngrid 16 --output outside2.h5
if run plain measure --input snap.hdf5 --ngrid 16 --box 200 --output agree.h5 --quiet &&
   run plain measure --input snap.hdf5 --ngrid 16 --box 400 --override-header --output forced.h5 --quiet &&
   run plain measure --input lattice.txt --box 50 --override-header --ngrid 16 --output wrapped.h5 --quiet; then
  pass "--box equal to the header's, and --override-header for a contradicting box or positions outside it"
else
  fail "--box 200 / --override-header: $(cat "$work/logs/stderr")"
fi
rm -f agree.h5 forced.h5 wrapped.h5

# --- Shot noise: one log line per input; warnings on stderr, also with --quiet.
if run plain measure --input snap.hdf5 --ngrid 16 --output lat.h5; then
  if grep -q '^shot noise: none subtracted (auto: particles near a displaced lattice (Header BispecLatticeICs = 1)' \
       "$work/logs/stdout"; then
    pass "shot noise of lattice ICs: the log line says none, and why"
  else
    fail "shot noise of lattice ICs: $(grep -i 'shot' "$work/logs/stdout")"
  fi
fi
if run plain measure --input lattice.txt --box 100 --ngrid 16 --output cat.h5; then
  line='^shot noise: Poisson \(auto: objects of a catalogue, taken as a Poisson sample\): P_shot = V/N = 1e\+06 / 512 objects = 1953.12 \(Mpc/h\)\^3'
  if grep -qE "$line" "$work/logs/stdout" && grep -q '512 objects from 1 file' "$work/logs/stdout"; then
    pass "shot noise of a catalogue: the log line gives the auto decision, P_shot and V/N; 'objects' read"
  else
    fail "shot noise of a catalogue: $(grep -iE 'shot|objects|particles' "$work/logs/stdout")"
  fi
fi
if run plain measure --input lattice.txt --box 100 --ngrid 16 --output cat_quiet.h5 --quiet; then
  if [ ! -s "$work/logs/stdout" ] && grep -q '^bispec: warning: P_shot = .*halo exclusion' "$work/logs/stderr" &&
     grep -q 'the Poisson subtraction is kept' "$work/logs/stderr" && ! grep -q 'lattice?' "$work/logs/stderr"; then
    pass "sub-Poisson catalogue with --quiet: no log, the halo-exclusion warning on stderr"
  else
    fail "sub-Poisson catalogue --quiet: stdout $(wc -c < "$work/logs/stdout") bytes; stderr: $(cat "$work/logs/stderr")"
  fi
fi
rm -f lat.h5 cat.h5 cat_quiet.h5

# --- A text table of 5 columns: the precise message, detected or not.
check plain "5-column text table, detected" "the first line has 5 columns" --input five.txt --box 100 --ngrid 16 \
  --output five.h5
check plain "5-column text table, --format text" "the first line has 5 columns" --input five.txt --format text \
  --box 100 --ngrid 16 --output five_text.h5

# --- --memory-budget: the amount a refusal asks for is enough.
if ! run plain measure --input snap.hdf5 --ngrid 32 --memory-budget 0.01 --output mb.h5 --quiet; then
  asked=$(grep -oE 'at least [0-9.]+ GB' "$work/logs/stderr" | grep -oE '[0-9.]+' | head -n 1)
  if [ -n "$asked" ] && run plain measure --input snap.hdf5 --ngrid 32 --memory-budget "$asked" --output mb.h5 --quiet
  then
    pass "--memory-budget $asked, the amount the refusal of 0.01 asked for, is enough"
  else
    fail "--memory-budget ${asked:-?} (asked for): $(cat "$work/logs/stderr")"
  fi
else
  fail "--memory-budget 0.01 was not refused"
fi
rm -f mb.h5

# --- The forms of a switch and --quiet, in subcommands that had them differently.
if run plain measure --input snap.hdf5 --ngrid 16 --interlace no --output i.h5 --quiet &&
   run plain theory power --z 0 --kmin 0.01 --kmax 0.1 --nk 3 --output p.txt --quiet; then
  pass "measure --interlace no, theory --quiet"
else
  fail "measure --interlace no / theory --quiet: $(cat "$work/logs/stderr")"
fi
rm -f i.h5 p.txt

# --- A suite folder: an INI file's output-dir is relative to the file; more realizations add members
# and keep the finished ones; another setting is refused, naming it.
mkdir conf
cat > conf/tiny.ini <<'INI'
[suite]
output-dir = results
realizations = 1
fnl = 100
minus-fnl = no
redshifts = 0
particles = 8
box = 400
ngrid = 16
evolve = none
one-loop = no
quiet = yes
INI
if run plain suite --config conf/tiny.ini && [ -s conf/results/members/r1_fnl0/z0.h5 ] && [ ! -e results ]; then
  pass "suite: output-dir of conf/tiny.ini is conf/results"
  kept=$(md5sum conf/results/members/r1_fnl0/z0.h5 conf/results/members/r1_fnl+100/z0.h5)
  if run plain suite --config conf/tiny.ini --realizations 2 --quiet no &&
     [ "$kept" = "$(md5sum conf/results/members/r1_fnl0/z0.h5 conf/results/members/r1_fnl+100/z0.h5)" ] &&
     [ -s conf/results/members/r2_fnl0/z0.h5 ] && [ -s conf/results/members/r2_fnl+100/z0.h5 ] &&
     grep -q '^realizations = 2$' conf/results/suite.ini &&
     [ "$(grep -c 'finished earlier, skipped' "$work/logs/stdout")" -eq 2 ]; then
    pass "suite: realizations 1 -> 2 adds r2's members and keeps r1's files"
  else
    fail "suite: realizations 1 -> 2: $(cat "$work/logs/stderr")"
  fi
  check_command plain "suite: another box into the folder" "box: 400 in the folder, 200 here" \
    suite --config conf/tiny.ini --box 200
else
  fail "suite into conf/results: $(cat "$work/logs/stderr")"
fi

finish new_user_cli

#!/usr/bin/env bash
# End-to-end error behaviour of `bispec measure` and of the other subcommands' output rules
# (docs/conventions.md: Command line), as a plain process and at 1 and 2 ranks:
# every bad invocation must exit non-zero within 20 s, print exactly one line on stderr that starts
# with "bispec:" and names the offending file or option, and leave the directory as it was (no
# output file, no temporary file, an existing output byte for byte unchanged).
# Usage: bash cli_errors.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

# Files the cases refer to; an unknown key on line 3 of the config file.
printf '[measure]\nngrid = 16\nngird = 16\n' > bad_key.ini
printf 'previous result, must survive\n' > existing.h5
printf 'previous table, must survive\n' > existing.txt
printf 'previous power table, must survive\n' > fresh.power.txt
mkdir snapdir
"$bispec" example --particles 16 --box 200 --output snap --quiet

for launch in plain 1 2; do
  check "$launch" "unknown option" "--bogus" \
    --input snap_005 --ngrid 16 --output bk.h5 --bogus 1
  check "$launch" "unknown INI key" "bad_key.ini:3" \
    --config bad_key.ini --input snap_005 --output bk.h5
  check "$launch" "missing --input" "--input" \
    --ngrid 16 --output bk.h5
  check "$launch" "unknown line-of-sight axis" "--los" \
    --input snap_005 --ngrid 16 --output bk.h5 --multipoles 0,2 --los w
  check "$launch" "odd multipole" "--multipoles" \
    --input snap_005 --ngrid 16 --output bk.h5 --multipoles 0,1
  check "$launch" "multipole above 6" "--multipoles" \
    --input snap_005 --ngrid 16 --output bk.h5 --multipoles 8
  check "$launch" "every line of sight with several inputs" "--rsd-axis" \
    --input snap_005 --input2 snap_005 --ngrid 16 --output bk.h5 --rsd-axis all --multipoles 2
  for bispectrum_option in --open-triangles --shapes "--kmax 0.2" --allow-aliasing "--shell-grid full" \
                           "--precision double"; do
    # shellcheck disable=SC2086
    check "$launch" "$bispectrum_option with --no-bispectrum" "${bispectrum_option%% *}: " \
      --input snap_005 --ngrid 16 --output bk.h5 --no-bispectrum $bispectrum_option
  done
  check "$launch" "--combinations with --no-bispectrum" "--combinations: chooses bispectra; not with --no-bispectrum" \
    --input snap_005 --input2 snap_005 --ngrid 16 --output bk.h5 --no-bispectrum --combinations AAB
  check "$launch" "malformed number" "--ngrid" \
    --input snap_005 --ngrid 12abc --output bk.h5
  check "$launch" "nonexistent input" "no_such_snapshot.hdf5" \
    --input no_such_snapshot.hdf5 --ngrid 16 --output bk.h5
  check "$launch" "existing output without --overwrite" "existing.h5" \
    --input no_such_snapshot.hdf5 --ngrid 16 --output existing.h5
  check "$launch" "existing text output without --overwrite" "existing.txt" \
    --input no_such_snapshot.hdf5 --ngrid 16 --output bk.h5 --text existing.txt
  # An existing directory is named as one, whichever reader is asked for.
  for format in auto gadget-hdf5 gadget mesh-hdf5; do
    check "$launch" "input is a directory (--format $format)" "snapdir: is a directory, not a" \
      --input snapdir --format "$format" --ngrid 16 --output bk.h5
  done
  check "$launch" "existing power table of --text" "fresh.power.txt" \
    --input snap.hdf5 --ngrid 16 --output bk.h5 --text fresh.txt
  check "$launch" "--text whose power table is the --output" "--text" \
    --input snap.hdf5 --ngrid 16 --output bk.power.txt --text bk.txt
  # kmax above k_Ny = pi 16 / 200 = 0.2513 h/Mpc even with --allow-aliasing: the message gives both.
  check "$launch" "kmax above Nyquist" "kmax = 0.5 h/Mpc is above the Nyquist frequency k_Ny = pi N / L = 0.251327 h/Mpc" \
    --input snap.hdf5 --ngrid 16 --kmax 0.5 --allow-aliasing --output bk.h5
  # A missing output folder: the file asked for and its folder, never a temporary name.
  check "$launch" "output folder missing" "nodir/bk.h5: cannot be written: folder 'nodir' does not exist" \
    --input snap.hdf5 --ngrid 16 --output nodir/bk.h5
  check_command "$launch" "example: output folder missing" \
    "nodir/x.hdf5: cannot be written: folder 'nodir' does not exist" example --output nodir/x
  check_command "$launch" "ics: output folder missing" \
    "nodir/x.hdf5: cannot be written: folder 'nodir' does not exist" ics --particles 8 --seed 1 --output nodir/x
  check_command "$launch" "theory: output folder missing" \
    "nodir/p.txt: cannot be written: folder 'nodir' does not exist" \
    theory power --z 0 --kmin 0.01 --kmax 1 --nk 4 --output nodir/p.txt
  check_command "$launch" "combine: member is a directory" "snapdir: is a directory, not a measurement file" \
    combine --output z0.h5 snapdir
done

finish cli_errors

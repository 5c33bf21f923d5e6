#!/usr/bin/env bash
# The SLURM job scripts of jobscripts/ run outside SLURM at toy size, with MPIRUN = mpirun -np 2:
#   measure.slurm      on a 16^3 `bispec example` snapshot;
#   suite_array.slurm  for every member index of a tiny suite (2 realizations x fNL 0, +100, -100,
#                      16^3 particles, 32^3 mesh, z = 0, 1), and one index past the last (must do
#                      nothing and succeed); then combine.slurm (combined files, tables, figures);
#   gadget4_ics.slurm  with GADGET4 set to a STAND-IN for Gadget-4 (which is not installed here):
#                      it checks the filled parameter file against the keys Gadget-4 requires
#                      (the list of its register_parameters(), not our template), that the IC file
#                      it names is readable HDF5 whose Header per-type arrays have exactly the
#                      NTYPES of jobscripts/gadget4/Config.sh (as Gadget-4's read_header_fields
#                      requires), and the output list is sane, and then "evolves" by copying the ICs
#                      to snapshot_000..002.hdf5 without the bispec Header attributes (Gadget-4
#                      writes its own Header) so that the measure step runs as on real outputs.
# And scripts/plot_suite.py on a synthetic combined directory (tests/regression/support_make_combined.py):
# every figure written as a PNG, a one-line error for a directory without combined files and for
# missing Python modules. Plot steps are skipped (said so) without python3-h5py/python3-matplotlib.
# Usage: bash jobscripts.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

skip() { echo "SKIP $*"; }
# The job scripts as they would run in a job: outside SLURM, with our program and 2 ranks.
export BISPEC="$bispec" BISPEC_REPO="$repo" MPIRUN="$mpiexec ${mpiexec_flags[*]} -np 2"
unset SLURM_SUBMIT_DIR SLURM_ARRAY_TASK_ID SLURM_JOB_ID MEMBER_INDEX SUITE SUITE_DIR STEPS RUN_DIR
# run_job LABEL [VAR=VALUE...] SCRIPT ARGS...: runs a job script with bash (60 s at most) in the
# environment given, its output in logs/LABEL.
run_job() {
  local label=$1
  shift
  local -a assignments=()
  while [[ "${1:-}" == *=* ]]; do assignments+=("$1"); shift; done
  local status=0
  timeout 60 env "${assignments[@]}" bash "$@" > "$work/logs/$label" 2>&1 || status=$?
  [ "$status" -eq 0 ] && return 0
  fail "$label: exit status $status"
  sed 's/^/    /' "$work/logs/$label" | tail -n 20
  return 1
}
# nonempty LABEL FILE...: every FILE exists and is non-empty.
nonempty() {
  local label=$1 missing=""
  shift
  for f in "$@"; do [ -s "$f" ] || missing="$missing $f"; done
  if [ -z "$missing" ]; then pass "$label ($# files)"; else fail "$label: missing or empty:$missing"; fi
}
is_hdf5() { [ "$(head -c 8 "$1" | od -An -c | tr -d ' \n')" = '211HDF\r\n032\n' ]; }
is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; }

# Python with numpy, h5py and matplotlib for the figures.
find_python numpy h5py matplotlib || skip "figures: no python3 with numpy, h5py and matplotlib (Debian: python3-h5py python3-matplotlib)"
has_subcommand() { "$bispec" --help 2>&1 | grep -qE "^[[:space:]]+$1[[:space:]]"; }

# ---------------------------------------------------------------- measure.slurm
if "$bispec" example --particles 16 --box 200 --output snap > "$work/logs/example" 2>&1; then
  mkdir -p measure
  run_job measure.slurm NGRID=16 MAS=cic INTERLACE=no FNL=-100 SEED=7 "$repo/jobscripts/measure.slurm" snap.hdf5 measure/bk.h5
  if [ -s measure/bk.h5 ]; then
    nonempty "measure.slurm: outputs" measure/bk.h5 measure/bk.txt
    if ! is_hdf5 measure/bk.h5; then fail "measure.slurm: bk.h5 is not HDF5"
    elif ! grep -qx '# fnl = -100' measure/bk.txt || ! grep -qx '# seed = 7' measure/bk.txt ||
         ! grep -qx '# n_ranks = 2' measure/bk.txt || ! grep -qx '# ngrid = 16' measure/bk.txt; then
      fail "measure.slurm: FNL, SEED, NGRID or the 2 ranks did not reach the measurement"
    else pass "measure.slurm: labels, grid and ranks as set"
    fi
  else
    fail "measure.slurm: no measure/bk.h5"
  fi
else
  fail "bispec example"; cat "$work/logs/example"
fi

# ---------------------------------------------------------------- suite_array.slurm, combine.slurm
if ! has_subcommand suite; then
  skip "suite_array.slurm, combine.slurm: this bispec has no 'suite' subcommand yet"
else
  cat > tiny_suite.ini <<'INI'
# A toy suite: 2 realizations x (0, +100, -100), 16^3 particles, 32^3 mesh, z = 0 and 1.
[suite]
output-dir   = suite_out
realizations = 2
first-seed   = 11
fnl          = 100
minus-fnl    = yes
redshifts    = 0,1
particles    = 16
box          = 400
ngrid        = 32
lpt          = 2
dk           = 3
threads      = 1
INI
  export SUITE=$PWD/tiny_suite.ini
  listing=$("$bispec" suite --config "$SUITE" --list-members 2> "$work/logs/list-members")
  members=$(awk '$1 == "members:" { print $2 }' <<< "$listing")
  if [ "$members" != 6 ]; then
    fail "suite --list-members: 'members: $members', expected 6"; cat "$work/logs/list-members"
  else
    ok=1
    for ((i = 0; i <= members; ++i)); do   # one index past the last: nothing to do, status 0
      run_job "suite_array.slurm[$i]" SLURM_ARRAY_TASK_ID="$i" "$repo/jobscripts/suite_array.slurm" || ok=0
    done
    if [ "$ok" = 1 ] && grep -q 'nothing to do' "$work/logs/suite_array.slurm[$members]"; then
      pass "suite_array.slurm: $members tasks, and task $members past the last does nothing"
    elif [ "$ok" = 1 ]; then
      fail "suite_array.slurm[$members]: did not say 'nothing to do'"
    fi
    expected=()
    # Lines "I r seed fnl [folder]": the folder is r{r}_fnl{0|+100|-100}.
    while read -r index realization _seed fnl _folder; do
      [[ "$index" =~ ^[0-9]+$ ]] || continue
      tag=$(awk -v f="$fnl" 'BEGIN { if (f == 0) print "0"; else printf "%+g\n", f }')
      expected+=("suite_out/members/r${realization}_fnl${tag}/z0.h5" "suite_out/members/r${realization}_fnl${tag}/z1.h5")
    done <<< "$listing"
    nonempty "suite_array.slurm: member files" "${expected[@]}"

    # submit_suite.sh against a stand-in sbatch that records its arguments and prints job ids.
    mkdir -p fake_bin
    # shellcheck disable=SC2016  # the stand-in's own $* and $0, expanded when it runs
    printf '%s\n' '#!/bin/bash' 'echo "$*" >> "${0%/*}/calls"' \
      'case "$*" in *--array*) echo "4242;cluster" ;; *) echo 4243 ;; esac' > fake_bin/sbatch
    chmod +x fake_bin/sbatch
    if run_job submit_suite.sh PATH="$PWD/fake_bin:$PATH" MAX_PARALLEL=2 "$repo/jobscripts/submit_suite.sh" --account=test &&
       grep -qx -- "--parsable --array=0-5%2 --account=test $repo/jobscripts/suite_array.slurm" fake_bin/calls &&
       grep -qx -- "--parsable --dependency=afterok:4242 --account=test $repo/jobscripts/combine.slurm" fake_bin/calls; then
      pass "submit_suite.sh: array 0-5%2, then combine after afterok:4242"
    else
      fail "submit_suite.sh: sbatch calls were: $(tr '\n' '|' < fake_bin/calls 2> /dev/null)"
    fi

    plot=no
    [ -n "$python" ] && plot=yes
    if run_job combine.slurm PLOT="$plot" PYTHON="${python:-python3}" PLOT_OPTIONS="--dpi 40" "$repo/jobscripts/combine.slurm"; then
      nonempty "combine.slurm: combined files and tables" suite_out/combined/z0.h5 suite_out/combined/z1.h5 \
        suite_out/combined/z0.equilateral.txt suite_out/combined/z1.squeezed.txt
      if [ "$plot" = yes ]; then
        nonempty "combine.slurm: the six figures, with the suite's power-spectrum theory beside them" \
          suite_out/plots/power.png suite_out/plots/bispectrum_{equilateral,isosceles,squeezed,generic1,generic2}.png \
          suite_out/combined/z0.power_theory.txt
        suite_figures=1
      else
        skip "combine.slurm figures: no python3 with h5py and matplotlib (PLOT=no)"
      fi
    fi
  fi
fi

# ---------------------------------------------------------------- gadget4_ics.slurm
# The stand-in for Gadget-4. It runs under mpirun -np 2 like the real code: every rank checks,
# rank 0 writes.
cat > fake_gadget4 <<'STANDIN'
#!/usr/bin/env bash
# STAND-IN for Gadget-4 in the jobscripts test: checks the parameter file, then "evolves" the ICs by
# copying them to one snapshot per output time. Not an N-body code.
set -u
param=${1:?usage: fake_gadget4 param.txt}
problem() { echo "fake_gadget4: $param: $*" >&2; exit 1; }
[ -r "$param" ] || problem "not readable"
value() { awk -v k="$1" '$1 == k { print $2 }' "$param"; }
# Every parameter Gadget-4 registers unconditionally (global_data_all_processes::register_parameters),
# plus ActivePartFracForPMinsteadOfEwald (TREEPM_NOTIMESPLIT) and the classes of NTYPES=2.
required="InitCondFile OutputDir SnapshotFileBase OutputListFilename OutputListOn Omega0 OmegaBaryon
  OmegaLambda Hubble HubbleParam BoxSize MaxMemSize TimeOfFirstSnapshot CpuTimeBetRestartFile
  TimeBetStatistics TimeBegin TimeMax TimeBetSnapshot UnitVelocity_in_cm_per_s UnitLength_in_cm
  UnitMass_in_g GravityConstantInternal ErrTolIntAccuracy ErrTolTheta ErrTolThetaMax ErrTolForceAcc
  MaxSizeTimestep MinSizeTimestep ArtBulkViscConst CourantFac DesNumNgb TopNodeFactor
  ActivePartFracForNewDomainDecomp MaxNumNgbDeviation ComovingIntegrationOn ICFormat SnapFormat
  NumFilesPerSnapshot MaxFilesWithConcurrentIO TypeOfOpeningCriterion TimeLimitCPU InitGasTemp
  MinEgySpec SofteningComovingClass0 SofteningMaxPhysClass0 SofteningClassOfPartType0
  SofteningClassOfPartType1 ActivePartFracForPMinsteadOfEwald"
for key in $required; do
  n=$(awk -v k="$key" '$1 == k' "$param" | wc -l)
  [ "$n" -eq 1 ] || problem "$key appears $n times, Gadget-4 needs it once"
done
# Gadget-4 also stops on a key it does not know: every non-comment line must be one of those.
unknown=$(awk 'NF >= 2 && $1 !~ /^%/ { print $1 }' "$param" | while read -r k; do
  case " $(echo $required) " in *" $k "*) ;; *) echo "$k" ;; esac; done)
[ -z "$unknown" ] || problem "keys Gadget-4 does not know: $unknown"
grep -v '^%' "$param" | grep -q '@[A-Z_]*@' && problem "unfilled template fields"
[ "$(value ICFormat)" = 3 ] && [ "$(value SnapFormat)" = 3 ] || problem "ICFormat/SnapFormat not 3 (HDF5)"
[ "$(value ComovingIntegrationOn)" = 1 ] && [ "$(value OutputListOn)" = 1 ] || problem "not a comoving run with an output list"
[ "$(value UnitLength_in_cm)" = 3.085678e24 ] && [ "$(value UnitMass_in_g)" = 1.989e43 ] &&
  [ "$(value UnitVelocity_in_cm_per_s)" = 1e5 ] || problem "units are not Mpc/h, 1e10 Msun/h, km/s"
awk -v a="$(value TimeBegin)" -v z="$EXPECT_Z_INITIAL" 'BEGIN { exit !((a * (1 + z) - 1) ^ 2 < 1e-12) }' ||
  problem "TimeBegin $(value TimeBegin) is not 1/(1+z_i), z_i = $EXPECT_Z_INITIAL"
awk -v m="$(value Omega0)" -v l="$(value OmegaLambda)" 'BEGIN { exit !((m + l - 1) ^ 2 < 1e-12) }' || problem "not flat"
[ "$(value BoxSize)" = "$EXPECT_BOX" ] || problem "BoxSize $(value BoxSize), expected $EXPECT_BOX"
awk -v s="$(value SofteningComovingClass0)" -v l="$EXPECT_BOX" -v n="$EXPECT_PARTICLES" \
  'BEGIN { r = s * n / l; exit !(r > 0.02 && r < 0.05) }' || problem "softening not ~1/30 of the spacing"
stem=$(value InitCondFile)
ics=$stem.hdf5
[ -r "$ics" ] || problem "IC file $ics not readable"
if command -v h5dump > /dev/null; then
  h5dump -H "$ics" > /dev/null 2>&1 || problem "h5dump -H cannot read $ics"
elif [ -n "${PLOT_PYTHON:-}" ]; then
  "$PLOT_PYTHON" -c 'import h5py, sys; f = h5py.File(sys.argv[1], "r"); f["Header"].attrs["BoxSize"]; f["PartType1/Coordinates"]' "$ics" 2> /dev/null ||
    problem "$ics is not an HDF5 snapshot with Header and PartType1/Coordinates"
else
  [ "$(head -c 4 "$ics" | od -An -c | tr -d ' ')" = '211HDF' ] || problem "$ics is not HDF5"
fi
# Gadget-4 stops unless each per-type Header array has exactly its build's NTYPES entries
# (read_header_fields in src/io/snap_io.cc); FAKE_GADGET4_NTYPES is the stand-in's "build".
attribute_length() {
  if command -v h5dump > /dev/null; then
    h5dump -a "/Header/$1" "$ics" 2> /dev/null | sed -n 's/.*DATASPACE  SIMPLE { ( \([0-9]*\) ).*/\1/p' | head -n 1
  elif [ -n "${PLOT_PYTHON:-}" ]; then
    "$PLOT_PYTHON" -c 'import h5py, sys; print(len(h5py.File(sys.argv[1], "r")["Header"].attrs[sys.argv[2]]))' "$ics" "$1" 2> /dev/null
  else
    problem "neither h5dump nor a python with h5py to read the Header of $ics"
  fi
}
for name in NumPart_ThisFile NumPart_Total NumPart_Total_HighWord MassTable; do
  length=$(attribute_length "$name")
  [ "$length" = "$FAKE_GADGET4_NTYPES" ] ||
    problem "Length of $name attribute (${length:-missing}) does not match NTYPES(ICS) ($FAKE_GADGET4_NTYPES)"
done
list=$(value OutputListFilename)
[ -r "$list" ] || problem "output list $list not readable"
awk 'NF { if (!($1 > 0 && $1 <= 1) || (n && $1 <= last)) bad = 1; last = $1; n++ } END { exit bad || n != 3 }' "$list" ||
  problem "output list $list: not 3 increasing scale factors in (0, 1]"
rank=${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-${SLURM_PROCID:-0}}}
[ "$rank" = 0 ] || exit 0
out=$(value OutputDir)
mkdir -p "$out"
n=0
while read -r a; do
  [ -n "$a" ] || continue
  snap=$(printf '%s/%s_%03d.hdf5' "$out" "$(value SnapshotFileBase)" "$n")
  cp "$ics" "$snap"
  # Gadget-4 writes its own Header: none of bispec's attributes (the lattice flag, fnl, seed) survive.
  if [ -n "${PLOT_PYTHON:-}" ]; then
    "$PLOT_PYTHON" -c 'import h5py, sys
header = h5py.File(sys.argv[1], "r+")["Header"]
for key in [k for k in header.attrs if k.startswith("Bispec") or k in ("fnl", "seed")]:
    del header.attrs[key]' "$snap" || problem "cannot drop the bispec attributes of $snap"
  fi
  n=$((n + 1))
done < "$list"
echo "fake_gadget4: copied the ICs to $n snapshots in $out (a stand-in, not an N-body run)"
STANDIN
chmod +x fake_gadget4

# Member index 5 of a 3-fNL suite: realization 2, fNL -100, seed FIRST_SEED + 1.
# The stand-in is "built" as jobscripts/gadget4/Config.sh says: its NTYPES.
config_ntypes=$(awk '$1 ~ /^NTYPES=/ { sub(/^NTYPES=/, "", $1); print $1 }' "$repo/jobscripts/gadget4/Config.sh")
export GADGET4=$PWD/fake_gadget4 PLOT_PYTHON=$python EXPECT_Z_INITIAL=99 EXPECT_BOX=400 EXPECT_PARTICLES=16
export FAKE_GADGET4_NTYPES=$config_ntypes
gadget_env=(MEMBER_INDEX=5 FIRST_SEED=21 PARTICLES=16 BOX=400 NGRID=16 MAS=cic INTERLACE=no
            "REDSHIFTS=0,1,2" RUN_DIR=gadget_run MAX_MEM_SIZE=100)
if has_subcommand ics; then
  gadget_steps="ics gadget measure"
else
  # Until `bispec ics` exists, a `bispec example` snapshot (the same Gadget-4 HDF5 layout) plays the ICs.
  skip "gadget4_ics.slurm ics step: this bispec has no 'ics' subcommand yet (ICs from 'bispec example')"
  gadget_steps="gadget measure"
  mkdir -p gadget_run/ics && cp snap.hdf5 gadget_run/ics/ics.hdf5
fi
if run_job gadget4_ics.slurm "${gadget_env[@]}" STEPS="$gadget_steps" "$repo/jobscripts/gadget4_ics.slurm"; then
  nonempty "gadget4_ics.slurm: ICs, parameter file, stand-in snapshots, measurements" \
    gadget_run/ics/ics.hdf5 gadget_run/param.txt gadget_run/outputs.txt \
    gadget_run/output/snapshot_000.hdf5 gadget_run/output/snapshot_002.hdf5 \
    gadget_run/measure/z0.h5 gadget_run/measure/z1.h5 gadget_run/measure/z2.h5 gadget_run/measure/z2.txt
  if grep -qx '# fnl = -100' gadget_run/measure/z0.txt && grep -qx '# seed = 22' gadget_run/measure/z0.txt; then
    pass "gadget4_ics.slurm: member 5 measured as fNL -100, seed 22"
  else
    fail "gadget4_ics.slurm: z0.txt does not carry fnl -100 and seed 22"
  fi
  if [ -n "$python" ]; then
    # The stand-in's outputs lack the lattice flag, as Gadget-4's do: the job still measures without
    # Poisson subtraction, and says so.
    if grep -qx '# shot_noise_mode = none' gadget_run/measure/z0.txt && grep -q 'shot noise: none' "$work/logs/gadget4_ics.slurm"; then
      pass "gadget4_ics.slurm: Gadget-4 outputs (no lattice flag) measured with --shot-noise none"
    else
      fail "gadget4_ics.slurm: z0.txt not measured with --shot-noise none: $(grep shot_noise gadget_run/measure/z0.txt | tr '\n' ' ')"
    fi
  else
    skip "gadget4_ics.slurm shot noise: no python with h5py to drop the lattice flag as Gadget-4 does"
  fi
  if awk 'NF { a[NR] = $1 } END { exit !(a[1] - 1/3 < 1e-9 && 1/3 - a[1] < 1e-9 && a[2] == 0.5 && a[3] == 1) }' gadget_run/outputs.txt; then
    pass "gadget4_ics.slurm: output list a = 1/3, 1/2, 1"
  else
    fail "gadget4_ics.slurm: output list $(tr '\n' ' ' < gadget_run/outputs.txt)"
  fi
fi
# ICs with another NTYPES than the Gadget-4 build's are refused as Gadget-4 refuses them.
if has_subcommand ics; then
  if env "${gadget_env[@]}" RUN_DIR=gadget_ntypes GADGET_NTYPES=6 STEPS="ics gadget" \
       bash "$repo/jobscripts/gadget4_ics.slurm" > "$work/logs/gadget_ntypes" 2>&1; then
    fail "gadget4_ics.slurm with GADGET_NTYPES=6 for a build with NTYPES=$config_ntypes: the stand-in accepted it"
  elif grep -q "Length of NumPart_ThisFile attribute (6) does not match NTYPES(ICS) ($config_ntypes)" "$work/logs/gadget_ntypes"; then
    pass "gadget4_ics.slurm: ICs with 6 types refused by a NTYPES=$config_ntypes build, as Gadget-4 does"
  else
    fail "gadget4_ics.slurm with GADGET_NTYPES=6: not refused for the array length"; tail -n 5 "$work/logs/gadget_ntypes"
  fi
fi
# Without GADGET4 the gadget step must stop with a message naming it.
if env -u GADGET4 "${gadget_env[@]}" STEPS=gadget bash "$repo/jobscripts/gadget4_ics.slurm" > "$work/logs/no_gadget" 2>&1; then
  fail "gadget4_ics.slurm without GADGET4: exit status 0"
elif grep -q GADGET4 "$work/logs/no_gadget"; then
  pass "gadget4_ics.slurm without GADGET4: stops, naming GADGET4"
else
  fail "gadget4_ics.slurm without GADGET4: message does not name GADGET4"; cat "$work/logs/no_gadget"
fi

# ---------------------------------------------------------------- scripts/plot_suite.py
plot=$repo/scripts/plot_suite.py
if [ -n "$python" ]; then
  # The full layout from synthetic data (theory with B_tree_nowiggle and power one-loop columns; the
  # shape-set tables from `bispec shapes`, generic sets inside this grid's kmax = 0.124 h/Mpc) when
  # the suite did not already draw every figure above.
  if [ -n "${suite_figures:-}" ]; then
    : # the figures of combine.slurm covered it (keeps the test short)
  elif "$python" "$here/support_make_combined.py" synthetic --ngrid 96 --redshifts 1,0 --realizations 4 > "$work/logs/synthetic" 2>&1 &&
     "$bispec" shapes --input synthetic/combined/z0.h5 --generic 0.06,0.09 --generic 0.1,0.11 --quiet &&
     "$bispec" shapes --input synthetic/combined/z1.h5 --generic 0.06,0.09 --generic 0.1,0.11 --quiet &&
     timeout 60 "$python" "$plot" synthetic --dpi 40 > "$work/logs/plot" 2>&1; then
    figures=()
    for name in bispectrum_equilateral bispectrum_isosceles bispectrum_squeezed bispectrum_generic1 bispectrum_generic2 power; do
      figures+=("synthetic/plots/$name.png")
    done
    nonempty "plot_suite.py: the six figures of a synthetic suite" "${figures[@]}"
    not_png=""
    for f in "${figures[@]}"; do [ -s "$f" ] && ! is_png "$f" && not_png="$not_png $f"; done
    if [ -z "$not_png" ]; then pass "plot_suite.py: figures are PNG files"; else fail "plot_suite.py: not PNG:$not_png"; fi
  else
    fail "plot_suite.py on a synthetic suite"; cat "$work/logs/synthetic" "$work/logs/plot"
  fi
  # Without -fNL members, theory or shape tables, to another folder, as PDF; --bispec makes the shape
  # tables (bispec shapes) and the theory.
  if "$python" "$here/support_make_combined.py" bare --ngrid 24 --redshifts 2 --realizations 2 --no-minus --no-theory > "$work/logs/bare" 2>&1 &&
     timeout 120 "$python" "$plot" bare/combined --output bare_plots --format pdf --dpi 40 --bispec "$bispec" > "$work/logs/plot_bare" 2>&1; then
    nonempty "plot_suite.py: no -fNL, no theory, PDF into --output" bare_plots/power.pdf bare_plots/bispectrum_equilateral.pdf \
      bare_plots/shapes/z2.equilateral.txt
  else
    fail "plot_suite.py on a bare suite"; cat "$work/logs/bare" "$work/logs/plot_bare"
  fi
  # Errors: one line naming the problem, non-zero exit.
  mkdir -p empty_suite
  for case_ in "empty_suite:no combined files" "no_such_dir:no such directory"; do
    dir=${case_%%:*} needle=${case_#*:}
    if "$python" "$plot" "$dir" > "$work/logs/stdout" 2> "$work/logs/stderr"; then
      fail "plot_suite.py $dir: exit status 0"
    elif [ "$(grep -c '' "$work/logs/stderr")" -ne 1 ] || ! grep -q "^plot_suite.py: .*$needle" "$work/logs/stderr"; then
      fail "plot_suite.py $dir: expected one line naming '$needle'"; cat "$work/logs/stderr"
    else
      pass "plot_suite.py $dir: $(cat "$work/logs/stderr")"
    fi
  done
  # python -S hides the site packages: the modules are missing, and the message names the Debian packages.
  if "$python" -S "$plot" synthetic > "$work/logs/stdout" 2> "$work/logs/stderr"; then
    fail "plot_suite.py without its modules: exit status 0"
  elif [ "$(grep -c '' "$work/logs/stderr")" -eq 1 ] && grep -q 'python3-h5py' "$work/logs/stderr" &&
       grep -q 'python3-matplotlib' "$work/logs/stderr"; then
    pass "plot_suite.py without its modules: $(cat "$work/logs/stderr")"
  else
    fail "plot_suite.py without its modules: expected one line naming python3-h5py and python3-matplotlib"; cat "$work/logs/stderr"
  fi
fi

echo "jobscripts: ${SECONDS} s"
finish jobscripts

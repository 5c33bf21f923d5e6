#!/bin/bash
# One member of the paper's N-body suite, start to finish (Sefusatti, Crocce & Desjacques 2010, §3):
#   1. ics:     `bispec ics` writes the initial conditions at z_i = 99 for one realization (seed)
#               and one fNL (docs/conventions.md: Initial conditions and Realization suites): a Gadget-4-layout HDF5 snapshot in Mpc/h, km/s.
#   2. gadget:  Gadget-4 evolves them to z = 0, writing snapshots at z = 2, 1, 0 (the paper's
#               outputs), with jobscripts/gadget4/param.txt filled in for this member.
#   3. measure: `bispec measure` on each output snapshot, labelled with the member's fNL and seed
#               (Gadget's headers do not carry them), into RUN_DIR/measure/z{z}.h5.
# Then, once all members are done, combine each redshift over the members (pairs by seed, splits by
# fNL) and draw the figures:
#     bispec combine --output results/nbody/combined/z0.h5 runs/r*_fnl*/measure/z0.h5   # z1, z2 alike
#     python3 scripts/plot_suite.py results/nbody
#
# Which member: REALIZATION (1..8) and FNL (0, 100, -100), or, for an array job over all members
# as `bispec suite` numbers them (I = 0..n-1, realization-major, fNL order 0, +f, -f):
#     sbatch --array=0-23 jobscripts/gadget4_ics.slurm      # 8 realizations x (0, +100, -100)
# The seed is FIRST_SEED + REALIZATION - 1 (the same field phi for the three fNL values of a
# realization, docs/conventions.md: Initial conditions), unless SEED is given.
#
# Gadget-4 is not part of bispec: build it with jobscripts/gadget4/Config.sh (its options match the
# parameter file: Gadget stops on a missing or an unknown parameter) and set GADGET4 to the
# executable. The parameter file's @NAME@ fields are filled in below with sed.
#
# Sizing for 1024^3 particles (estimates, check them with a smaller run first): Gadget-4's TreePM
# needs roughly 150-200 bytes per particle (~200 GB in all) plus the PM mesh, i.e. 8 nodes of 32
# cores with >= 64 GB each at MaxMemSize ~3000 MB per rank; a run to z = 0 costs of order 1e4
# core-hours, so ask for enough time (TimeLimitCPU stops Gadget cleanly with restart files before
# the limit; resubmit with GADGET_RESTART=1 STEPS="gadget measure" to continue). The ICs need
# ~60-80 GB spread over the ranks, the measurements those of measure.slurm.
#
# Environment (all optional except GADGET4 for the gadget step; paper values as defaults):
#   GADGET4            Gadget-4 executable (required for the gadget step)
#   BISPEC             the program          (default: build/bin/bispec of the repository)
#   MPIRUN             how to start ranks   (default: srun), used for ics, Gadget-4 and measure
#   BISPEC_REPO        the repository       (default: the directory sbatch was run in)
#   STEPS              which steps          (default: "ics gadget measure")
#   REALIZATION, FNL   the member           (default: 1, 0; or from MEMBER_INDEX / SLURM_ARRAY_TASK_ID
#                      with FNL_AMPLITUDE (100) and MINUS_FNL (yes))
#   FIRST_SEED, SEED   seeds                (default: 1; SEED = FIRST_SEED + REALIZATION - 1)
#   PARTICLES, BOX     1024 per side, 1600 Mpc/h
#   Z_INITIAL          99                   LPT   1 (Zel'dovich, as the paper; 2 for 2LPT)
#   REDSHIFTS          0,1,2                TRANSFER  eh98 (or a CAMB transfer file)
#   OMEGA_M, OMEGA_B, HUBBLE   0.279, 0.0462, 0.7 (flat: Omega_Lambda = 1 - OMEGA_M)
#   NFILES             IC pieces (1)        SNAP_NFILES  pieces per Gadget snapshot (1)
#   SOFTENING          Mpc/h (default: BOX / PARTICLES / 30)
#   MAX_MEM_SIZE       MB per rank for Gadget-4 (3000)   TIME_LIMIT_CPU  seconds (85000)
#   GADGET_RESTART     restart flag passed to Gadget-4 (unset: a new run; 1: from restart files)
#   RUN_DIR            this member's folder (default: runs/r{REALIZATION}_fnl{0|+100|-100})
#   NGRID, MAS, INTERLACE, DK   measurement settings (512, pcs, yes, 3), as in measure.slurm
#   GADGET_NTYPES      particle types of the Gadget-4 build (default: NTYPES of jobscripts/gadget4/Config.sh);
#                      Gadget-4 stops unless the ICs' Header arrays have exactly that many entries
#   SHOT_NOISE         --shot-noise of the measurements (default none: the particles started on a
#                      lattice, whose discreteness noise is far below Poisson before shell crossing and
#                      tends towards, but does not equal, Poisson after it (docs/conventions.md:
#                      Estimators); Gadget-4 does not copy the ICs' lattice flag, so `auto` would
#                      subtract the full Poisson 1/n and make P < 0 where the power is low)
#   OVERWRITE          yes: remake ICs that exist (otherwise they are kept and reused)
#SBATCH --job-name=bispec-gadget4
#SBATCH --nodes=8
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --mem=0
#SBATCH --time=24:00:00
#SBATCH --output=bispec-gadget4-%j.log

set -euo pipefail
repo=${BISPEC_REPO:-${SLURM_SUBMIT_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}}
bispec=${BISPEC:-$repo/build/bin/bispec}
read -r -a mpirun <<< "${MPIRUN:-srun}"
steps=" ${STEPS:-ics gadget measure} "
say() { echo "gadget4_ics: $*"; }
die() { echo "gadget4_ics: $*" >&2; exit 1; }

# module load openmpi fftw hdf5 gsl   # site-specific: what bispec and Gadget-4 were built with

# ---- The member
fnl_amplitude=${FNL_AMPLITUDE:-100}
member=${MEMBER_INDEX:-${SLURM_ARRAY_TASK_ID:-}}
if [ -n "$member" ]; then
  per_realization=3
  case "${MINUS_FNL:-yes}" in no | false | 0) per_realization=2 ;; esac
  realization=$((member / per_realization + 1))
  case $((member % per_realization)) in
    0) fnl=0 ;;
    1) fnl=$fnl_amplitude ;;
    2) fnl=-$fnl_amplitude ;;
  esac
else
  realization=${REALIZATION:-1}
  fnl=${FNL:-0}
fi
seed=${SEED:-$((${FIRST_SEED:-1} + realization - 1))}
fnl_tag=$(awk -v f="$fnl" 'BEGIN { if (f == 0) print "0"; else printf "%+g\n", f }')

particles=${PARTICLES:-1024}
box=${BOX:-1600}
z_initial=${Z_INITIAL:-99}
omega_m=${OMEGA_M:-0.279}
omega_b=${OMEGA_B:-0.0462}
hubble=${HUBBLE:-0.7}
run_dir=${RUN_DIR:-runs/r${realization}_fnl${fnl_tag}}
mkdir -p "$run_dir"
run_dir=$(cd "$run_dir" && pwd)   # Gadget runs inside it: absolute paths from here on
ic_stem=$run_dir/ics/ics
# NTYPES of the Gadget-4 build that reads the ICs: the project's own Config.sh says how it is built.
gadget_ntypes=${GADGET_NTYPES:-$(awk '$1 ~ /^NTYPES=/ { sub(/^NTYPES=/, "", $1); print $1 }' "$repo/jobscripts/gadget4/Config.sh")}
[ -n "$gadget_ntypes" ] || die "no NTYPES in $repo/jobscripts/gadget4/Config.sh (or set GADGET_NTYPES)"
shot_noise=${SHOT_NOISE:-none}
say "realization $realization, seed $seed, fnl $fnl, ${particles}^3 particles in ${box} Mpc/h -> $run_dir"

# Output times: scale factors a = 1/(1+z), increasing, so snapshot_000 is the highest redshift.
# Each line "a z" (z printed as the members' file names use it, %g).
outputs=$(echo "${REDSHIFTS:-0,1,2}" | tr ',' '\n' | awk 'NF { printf "%.10f %g\n", 1 / (1 + $1), $1 }' | sort -g)
[ -n "$outputs" ] || die "REDSHIFTS is empty"

# ---- 1. Initial conditions at z_i
if [[ $steps == *" ics "* ]]; then
  if { [ -e "$ic_stem.hdf5" ] || [ -e "$ic_stem.0.hdf5" ]; } && [ "${OVERWRITE:-no}" != yes ]; then
    say "ICs $ic_stem exist: kept (OVERWRITE=yes remakes them)"
  else
    mkdir -p "$run_dir/ics"
    "${mpirun[@]}" "$bispec" ics \
      --particles "$particles" --box "$box" --seed "$seed" --fnl="$fnl" \
      --redshift "$z_initial" --redshift-initial "$z_initial" \
      --lpt "${LPT:-1}" --transfer "${TRANSFER:-eh98}" \
      --nfiles "${NFILES:-1}" --gadget-ntypes "$gadget_ntypes" \
      --h "$hubble" --omega-m "$omega_m" --omega-b "$omega_b" \
      --output "$ic_stem" --overwrite
  fi
fi

# ---- 2. Gadget-4 from z_i to z = 0
if [[ $steps == *" gadget "* ]]; then
  gadget=${GADGET4:?set GADGET4 to the Gadget-4 executable (built with jobscripts/gadget4/Config.sh)}
  [ -e "$ic_stem.hdf5" ] || [ -e "$ic_stem.0.hdf5" ] || die "no ICs $ic_stem.hdf5: run the ics step first"
  awk '{ print $1 }' <<< "$outputs" > "$run_dir/outputs.txt"
  softening=${SOFTENING:-$(awk -v l="$box" -v n="$particles" 'BEGIN { printf "%.6g", l / n / 30 }')}
  snap_nfiles=${SNAP_NFILES:-1}
  time_begin=$(awk -v z="$z_initial" 'BEGIN { printf "%.10g", 1 / (1 + z) }')
  omega_l=$(awk -v m="$omega_m" 'BEGIN { printf "%.10g", 1 - m }')
  # The template's fields; paths contain '/', so sed uses '|' (no path may contain '|').
  sed -e "s|@IC_STEM@|$ic_stem|" \
      -e "s|@OUTPUT_DIR@|$run_dir/output|" \
      -e "s|@OUTPUT_LIST@|$run_dir/outputs.txt|" \
      -e "s|@SNAP_NFILES@|$snap_nfiles|" \
      -e "s|@MAX_CONCURRENT_IO@|${MAX_CONCURRENT_IO:-$snap_nfiles}|" \
      -e "s|@TIME_LIMIT_CPU@|${TIME_LIMIT_CPU:-85000}|" \
      -e "s|@MAX_MEM_SIZE@|${MAX_MEM_SIZE:-3000}|" \
      -e "s|@TIME_BEGIN@|$time_begin|" \
      -e "s|@OMEGA_M@|$omega_m|" -e "s|@OMEGA_L@|$omega_l|" -e "s|@OMEGA_B@|$omega_b|" \
      -e "s|@HUBBLE_PARAM@|$hubble|" \
      -e "s|@BOX_SIZE@|$box|" \
      -e "s|@SOFTENING@|$softening|g" \
      "$repo/jobscripts/gadget4/param.txt" > "$run_dir/param.txt"
  if grep -v '^%' "$run_dir/param.txt" | grep '@[A-Z_]*@'; then die "unfilled fields left in $run_dir/param.txt"; fi
  mkdir -p "$run_dir/output"
  say "Gadget-4: $gadget $run_dir/param.txt ${GADGET_RESTART:-} (softening $softening Mpc/h)"
  (cd "$run_dir" && "${mpirun[@]}" "$gadget" param.txt ${GADGET_RESTART:+"$GADGET_RESTART"})
fi

# ---- 3. P(k) and B(k1,k2,k3) of each output
if [[ $steps == *" measure "* ]]; then
  mkdir -p "$run_dir/measure"
  interlace=()
  case "${INTERLACE:-yes}" in yes | true | 1) interlace=(--interlace) ;; esac
  number=0
  # The list is read on descriptor 3: srun and mpirun read (and swallow) standard input.
  while read -r -u 3 a z; do
    snap=$(printf '%s/output/snapshot_%03d' "$run_dir" "$number")
    multi=$(printf '%s/output/snapdir_%03d/snapshot_%03d' "$run_dir" "$number" "$number")
    if [ -e "$snap.hdf5" ]; then input=$snap.hdf5
    elif [ -e "$multi.0.hdf5" ]; then input=$multi   # the stem: measure reads every piece
    else die "no Gadget-4 output $snap.hdf5 (or $multi.0.hdf5) for z = $z (a = $a)"
    fi
    say "measure z = $z: $input (shot noise: $shot_noise)"
    "${mpirun[@]}" "$bispec" measure \
      --input "$input" --ngrid "${NGRID:-512}" --mas "${MAS:-pcs}" "${interlace[@]}" --dk "${DK:-3}" \
      --shot-noise "$shot_noise" \
      --fnl="$fnl" --seed "$seed" \
      --output "$run_dir/measure/z$z.h5" --text "$run_dir/measure/z$z.txt" --overwrite
    number=$((number + 1))
  done 3<<< "$outputs"
  say "measurements in $run_dir/measure/"
fi

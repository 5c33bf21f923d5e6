#!/usr/bin/env bash
# Large-scale equilateral Q of evolved fields against 2LPT of the same field at z = 0, at one lattice
# and at twice its particles per side (the same Fourier modes: ics draws its phases per wavevector).
# At k < 0.06 h/Mpc in a 1600 Mpc/h box 2LPT's Q is close to right, so Q_evolved − Q_2LPT measures
# what the N-body code adds there. Each evolved field is measured together with a 2LPT field as
# input A (the same mesh, interlaced CIC, no shot noise subtracted), so the two share every mode.
#
# Usage: bench/q_vs_2lpt.sh [PARTICLES] [BOX] [SNAPSHOT ...]
#   PARTICLES (default 128) and twice that per side; BOX (1600 Mpc/h).
#   SNAPSHOT: z = 0 snapshots of another code run from this script's ICs (KEEP=DIR keeps them as
#   DIR/ics{N}.hdf5), each compared with the 2LPT field of its particle count.
# Environment: BISPEC_BIN (build/bin/bispec), RANKS (2), SEED (1), KERNELS ("chosen fastpm": evolve's
#   --pm-kernel values, 20 steps on a 2x mesh), NGRID (256), DK (2), KMAX_Q (0.06), TWIN (1: also
#   run twice the particles; 0: only PARTICLES), KEEP (a folder to keep everything in).
# Prints, per run, Q − Q_2LPT in the equilateral bins with k_eff < KMAX_Q and their mean, and
# P/P_2LPT in the same shells; and, between the two resolutions of each run, the change in Q against
# the finer 2LPT field (the coarse 2LPT field itself is printed against the fine one first).
set -euo pipefail
cd "$(dirname "$0")/.."
np=${1:-128} box=${2:-1600}
shift $(( $# < 2 ? $# : 2 ))
bin=$(realpath "${BISPEC_BIN:-build/bin/bispec}")
ranks=${RANKS:-2} seed=${SEED:-1} kernels=${KERNELS:-chosen fastpm}
ngrid=${NGRID:-256} dk=${DK:-2} kmax_q=${KMAX_Q:-0.06} twin=${TWIN:-1}
source scripts/mpi-flags.bash
mpi_flags_for "$ranks"
source scripts/find-python.bash
find_python h5py numpy || { echo "q_vs_2lpt: needs python3 with numpy and h5py"; exit 1; }
work=${KEEP:-$(mktemp -d)}
mkdir -p "$work"
[ -n "${KEEP:-}" ] || trap 'rm -rf "$work"' EXIT
run() { mpirun "${mpi_flags[@]}" -np "$ranks" "$bin" "$@"; }
sizes=$np
[ "$twin" = 0 ] || sizes="$np $((2 * np))"

compare() {  # compare LABEL A.hdf5 B.hdf5: Q_B − Q_A and P_B/P_A
  local out=$work/cmp_$1.h5
  run measure --input "$2" --input2 "$3" --combinations AAA,BBB --ngrid "$ngrid" --dk "$dk" \
    --kmax "$(awk -v k="$kmax_q" 'BEGIN { print 1.4 * k }')" --interlace --shot-noise none \
    --output "$out" --quiet --overwrite
  "$python" - "$1" "$out" "$kmax_q" <<'EOF'
import sys, h5py, numpy as np
label, path, kmax = sys.argv[1], sys.argv[2], float(sys.argv[3])
with h5py.File(path, "r") as f:
    a, b = f["bispectrum_AAA"], f["bispectrum_BBB"]
    eq = (a["i1"][:] == a["i2"][:]) & (a["i2"][:] == a["i3"][:]) & (a["k1_eff"][:] < kmax)
    dq = b["Q"][:][eq] - a["Q"][:][eq]
    k, pa, pb = f["power_AA/k_eff"][:], f["power_AA/P"][:], f["power_BB/P"][:]
    shells = (k < kmax) & (k > 0)
print("%-28s dQ %s  mean %+.3f" % (label, " ".join("%+.3f" % x for x in dq), dq.mean()))
print("%-28s P/P_A %s" % ("", " ".join("%.3f" % x for x in (pb / pa)[shells])))
EOF
}

for n in $sizes; do
  run ics --particles "$n" --box "$box" --seed "$seed" --redshift 49 --output "$work/ics$n" --quiet --overwrite
  run ics --particles "$n" --box "$box" --seed "$seed" --redshift 0 --output "$work/lpt$n" --quiet --overwrite
  for kernel in $kernels; do
    run evolve --input "$work/ics$n.hdf5" --output "$work/ev_${kernel//[:.]/_}_$n" --pm-kernel "$kernel" \
      --quiet --overwrite
  done
done
fine=$np
[ "$twin" = 0 ] || { fine=$((2 * np)); compare "2LPT $np (A: 2LPT $fine)" "$work/lpt$fine.hdf5" "$work/lpt$np.hdf5"; }
for kernel in $kernels; do
  for n in $sizes; do
    compare "$kernel $n^3" "$work/lpt$n.hdf5" "$work/ev_${kernel//[:.]/_}_${n}_z0.hdf5"
  done
  [ "$twin" = 0 ] || compare "$kernel $np^3 (A: $kernel $fine^3)" \
    "$work/ev_${kernel//[:.]/_}_${fine}_z0.hdf5" "$work/ev_${kernel//[:.]/_}_${np}_z0.hdf5"
done
for snap in "$@"; do
  n=$("$python" -c "import h5py, sys; print(round(int(h5py.File(sys.argv[1])['Header'].attrs['NumPart_Total'][1]) ** (1 / 3)))" "$snap")
  compare "$(basename "$snap") $n^3" "$work/lpt$n.hdf5" "$snap"
done

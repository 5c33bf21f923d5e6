#!/usr/bin/env bash
# What the suite's particles resolve: one seed evolved at the suite's resolution and at twice the
# particles per side (a finer PM mesh with them), the same Fourier modes in both (ics draws its phases
# per wavevector), both measured as the suite measures. Prints P and equilateral B of the coarse run over
# the twin's at each redshift and k, and the largest k up to which P stays within 2% and B_eq within 5%.
#
# Usage: bench/resolution_twin.sh [PARTICLES] [BOX] [NGRID]
#   PARTICLES (default 128), BOX (1600 Mpc/h), NGRID (the measurement mesh, 128): the suite's settings.
# Environment: BISPEC_BIN (build/bin/bispec), RANKS (2), STEPS (20), TWIN_STEPS (STEPS), SEED (1),
#   PM_FACTOR (2: the PM mesh per side over the lattice, for both runs), PM_KERNEL (evolve's
#   --pm-kernel, default chosen), REDSHIFTS (2,1,0), DK (3),
#   KEEP (a folder to keep the measurements in).
set -euo pipefail
cd "$(dirname "$0")/.."
np=${1:-128} box=${2:-1600} ngrid=${3:-128}
bin=$(realpath "${BISPEC_BIN:-build/bin/bispec}")
ranks=${RANKS:-2} steps=${STEPS:-20} twin_steps=${TWIN_STEPS:-${STEPS:-20}} seed=${SEED:-1}
factor=${PM_FACTOR:-2} kernel=${PM_KERNEL:-chosen} redshifts=${REDSHIFTS:-2,1,0} dk=${DK:-3}
source scripts/mpi-flags.bash
mpi_flags_for "$ranks"
source scripts/find-python.bash
find_python h5py numpy || { echo "resolution_twin: needs python3 with numpy and h5py"; exit 1; }
work=${KEEP:-$(mktemp -d)}
mkdir -p "$work"
[ -n "${KEEP:-}" ] || trap 'rm -rf "$work"' EXIT
run() { mpirun "${mpi_flags[@]}" -np "$ranks" "$bin" "$@"; }

for n in "$np" $((2 * np)); do
  s=$steps
  [ "$n" -eq "$np" ] || s=$twin_steps
  start=$(date +%s.%N)
  run ics --particles "$n" --box "$box" --seed "$seed" --fnl 0 --redshift 49 --output "$work/ics$n" --quiet --overwrite
  run evolve --input "$work/ics$n.hdf5" --output "$work/ev$n" --redshifts "$redshifts" --steps "$s" \
    --pm-grid $((factor * n)) --pm-kernel "$kernel" --quiet --overwrite
  rm -f "$work/ics$n.hdf5"
  for z in ${redshifts//,/ }; do
    run measure --input "$work/ev${n}_z$z.hdf5" --ngrid "$ngrid" --interlace --dk "$dk" \
      --output "$work/m${n}_z$z.h5" --quiet --overwrite
    rm -f "$work/ev${n}_z$z.hdf5"
  done
  echo "${n}^3 particles, PM ${factor}x, $s steps: $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.0f", b - a }') s"
done

"$python" - "$work" "$np" "$redshifts" <<'PY'
import sys
import h5py, numpy as np
work, np_, redshifts = sys.argv[1], int(sys.argv[2]), sys.argv[3].split(",")
for z in redshifts:
    coarse, fine = h5py.File(f"{work}/m{np_}_z{z}.h5"), h5py.File(f"{work}/m{2 * np_}_z{z}.h5")
    k = coarse["power/k_eff"][:]
    rp = coarse["power/P"][:] / fine["power/P"][:]
    b = coarse["bispectrum"]
    eq = (b["i1"][:] == b["i2"][:]) & (b["i2"][:] == b["i3"][:])
    keq = b["k1_eff"][:][eq]
    rb = b["B"][:][eq] / fine["bispectrum/B"][:][eq]
    # The largest k up to which every shell (bin) holds: P within 2%, B_eq within 5%.
    def reach(ks, r, tol):
        bad = np.nonzero(np.abs(r - 1) > tol)[0]
        return ks[bad[0] - 1] if len(bad) and bad[0] > 0 else (ks[-1] if not len(bad) else 0.0)
    print(f"z = {z}: P within 2% up to k = {reach(k, rp, 0.02):.3f}, B_eq within 5% up to k = {reach(keq, rb, 0.05):.3f} h/Mpc")
    print("  k      P/P_twin   | k      B_eq/B_eq_twin")
    for i in range(max(len(k), len(keq))):
        left = f"  {k[i]:.4f} {rp[i]:.4f}   " if i < len(k) else " " * 22
        right = f"| {keq[i]:.4f} {rb[i]:.4f}" if i < len(keq) else ""
        print(left + right)
PY

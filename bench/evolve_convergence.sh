#!/usr/bin/env bash
# Convergence of `bispec evolve` (docs/evolve.md): one `bispec ics` realization (NP^3 particles in
# L Mpc/h, 2LPT at z = ZI) evolved to z = 0 with 10, 20, 40 and 80 steps on PM grids of 1x and 2x the
# particle lattice, each measured (`bispec measure`, CIC, interlaced, N = NP); prints P(k) and the
# equilateral B(k) at a few k, each run against the run with the most steps on the largest grid, as
# a Markdown table, then the equilateral Q of each run minus that reference's in every bin to k = 0.15.
# Usage: bench/evolve_convergence.sh [NP=64] [L=800] [ZI=49] [RANKS=2] [STEPS="10 20 40 80"] [FACTORS="1 2"]
set -euo pipefail
cd "$(dirname "$0")/.."
np=${1:-64}
box=${2:-800}
zi=${3:-49}
ranks=${4:-2}
steps_list=${5:-10 20 40 80}
factors=${6:-1 2}
bin=$(realpath "${BISPEC_BIN:-build/bin/bispec}")
source scripts/mpi-flags.bash
mpi_flags_for 3  # up to 3 ranks below
flags=("${mpi_flags[@]}")
work=${BISPEC_WORK:-$(mktemp -d)}
mkdir -p "$work"
python=""
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c 'import numpy, h5py' 2>/dev/null; then python=$candidate; break; fi
done
mpirun "${flags[@]}" -np "$ranks" "$bin" ics --particles "$np" --box "$box" --seed 1 --redshift "$zi" \
  --output "$work/ics" --quiet --overwrite
for factor in $factors; do
  pm=$((factor * np))
  for steps in $steps_list; do
    tag="s${steps}_pm${pm}"
    [ -f "$work/$tag.h5" ] && continue
    mpirun "${flags[@]}" -np "$ranks" "$bin" evolve --input "$work/ics.hdf5" --output "$work/$tag" --steps "$steps" \
      --pm-grid "$pm" --overwrite --quiet
    mpirun "${flags[@]}" -np "$ranks" "$bin" measure --input "$work/${tag}_z0.hdf5" --ngrid "$np" --interlace \
      --cache-dir "$work/cache" --output "$work/$tag.h5" --overwrite --quiet
    rm -f "$work/${tag}_z0.hdf5"
    echo "done $tag" >&2
  done
done
"$python" - "$work" "$np" "$steps_list" "$factors" <<'PY'
import sys, h5py, numpy as np
work, np_ = sys.argv[1], int(sys.argv[2])
steps_list = [int(s) for s in sys.argv[3].split()]
pms = [int(f) * np_ for f in sys.argv[4].split()]
ref = f"{work}/s{max(steps_list)}_pm{max(pms)}.h5"
def load(name, column="B"):
    with h5py.File(name, "r") as f:
        p = f["power"]; b = f["bispectrum"]
        eq = (b["i1"][:] == b["i2"][:]) & (b["i2"][:] == b["i3"][:])
        return p["k_eff"][:], p["P"][:], b["k1_eff"][:][eq], b[column][:][eq]
kr, Pr, kbr, Br = load(ref)
kp = [0.05, 0.1, 0.15]
ip = [int(np.argmin(abs(kr - k))) for k in kp]
ib = [int(np.argmin(abs(kbr - k))) for k in kp]
print("| steps | PM grid | " + " | ".join(f"P({kr[i]:.3f})" for i in ip) + " | " +
      " | ".join(f"B_eq({kbr[i]:.3f})" for i in ib) + " |")
print("|---|---|" + "---|" * (len(ip) + len(ib)))
for pm in pms:
    for steps in steps_list:
        k, P, kb, B = load(f"{work}/s{steps}_pm{pm}.h5")
        cells = [f"{P[i]:.4g} ({P[i] / Pr[i] - 1:+.1%})" for i in ip] + [f"{B[i]:.4g} ({B[i] / Br[i] - 1:+.1%})" for i in ib]
        print(f"| {steps} | {pm}^3 | " + " | ".join(cells) + " |")
_, _, kq, Qr = load(ref, "Q")
use = kq <= 0.15
print()
print("| steps | PM grid | " + " | ".join(f"ΔQ_eq({k:.3f})" for k in kq[use]) + " |")
print("|---|---|" + "---|" * int(use.sum()))
for pm in pms:
    for steps in steps_list:
        _, _, _, Q = load(f"{work}/s{steps}_pm{pm}.h5", "Q")
        print(f"| {steps} | {pm}^3 | " + " | ".join(f"{d:+.4f}" for d in (Q - Qr)[use]) + " |")
PY

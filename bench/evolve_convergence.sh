#!/usr/bin/env bash
# Convergence of `bispec evolve` (docs/evolve.md): one `bispec ics` realization (NP^3 particles in
# L Mpc/h, 2LPT at z = ZI) evolved to z = 0 with 10, 20, 40 and 80 steps on PM grids of 1x and 2x the
# particle lattice, each measured (`bispec measure`, CIC, interlaced, N = NP); prints P(k) and the
# equilateral B(k) at a few k, each run against the 80-step 2x run, as a Markdown table.
# Usage: bench/evolve_convergence.sh [NP=64] [L=800] [ZI=49] [RANKS=2]
set -euo pipefail
cd "$(dirname "$0")/.."
np=${1:-64}
box=${2:-800}
zi=${3:-49}
ranks=${4:-2}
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
for pm in $np $((2 * np)); do
  for steps in 10 20 40 80; do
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
"$python" - "$work" "$np" <<'PY'
import sys, h5py, numpy as np
work, np_ = sys.argv[1], int(sys.argv[2])
ref = f"{work}/s80_pm{2 * np_}.h5"
def load(name):
    with h5py.File(name, "r") as f:
        p = f["power"]; b = f["bispectrum"]
        eq = (b["i1"][:] == b["i2"][:]) & (b["i2"][:] == b["i3"][:])
        return p["k_eff"][:], p["P"][:], b["k1_eff"][:][eq], b["B"][:][eq]
kr, Pr, kbr, Br = load(ref)
kp = [0.05, 0.1, 0.15]
ip = [int(np.argmin(abs(kr - k))) for k in kp]
ib = [int(np.argmin(abs(kbr - k))) for k in kp]
print("| steps | PM grid | " + " | ".join(f"P({kr[i]:.3f})" for i in ip) + " | " +
      " | ".join(f"B_eq({kbr[i]:.3f})" for i in ib) + " |")
print("|---|---|" + "---|" * (len(ip) + len(ib)))
for pm in (np_, 2 * np_):
    for steps in (10, 20, 40, 80):
        k, P, kb, B = load(f"{work}/s{steps}_pm{pm}.h5")
        cells = [f"{P[i]:.4g} ({P[i] / Pr[i] - 1:+.1%})" for i in ip] + [f"{B[i]:.4g} ({B[i] / Br[i] - 1:+.1%})" for i in ib]
        print(f"| {steps} | {pm}^3 | " + " | ".join(cells) + " |")
PY

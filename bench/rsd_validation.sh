#!/usr/bin/env bash
# Redshift-space multipoles of `bispec measure --rsd-axis A --multipoles 0,2,4` against linear and
# tree-level theory (docs/redshift-space.md): SEEDS realizations of 2LPT fields at redshift Z (NP^3
# particles in L Mpc/h, `bispec ics` with velocities), each measured in redshift space along x, y and
# z on an NP^3 mesh (interlaced CIC, shell width DK k_f), then
#   1. the mean over seeds and axes of P2/P0 at k < 0.03 h/Mpc against Kaiser's
#      (4f/3 + 4f^2/7)/(1 + 2f/3 + f^2/5), with f from `bispec theory summary`;
#   2. B0 and B2 on each leg for triangles with every side below 0.05 h/Mpc against
#      `bispec theory bispectrum --rsd --from` at the effective triangles: chi^2/dof with the Gaussian
#      errors the measurements give (B{l}_{j}_var_gauss along z), and with the error of the mean from
#      the scatter over the seeds (each seed's three axes averaged first).
# Prints both as Markdown tables; the measurements stay in WORK (default: a new temporary folder).
# Usage: bench/rsd_validation.sh [NP=128] [L=1600] [SEEDS=8] [RANKS=2] [Z=0] [DK=2]
set -euo pipefail
cd "$(dirname "$0")/.."
np=${1:-128}
box=${2:-1600}
seeds=${3:-8}
ranks=${4:-2}
z=${5:-0}
dk=${6:-2}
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
[ -n "$python" ] || { echo "rsd_validation.sh: needs python3 with numpy and h5py" >&2; exit 1; }
run() { mpirun "${flags[@]}" -np "$ranks" "$bin" "$@"; }

for seed in $(seq 1 "$seeds"); do
  if [ ! -f "$work/s${seed}_z.h5" ]; then
    run ics --particles "$np" --box "$box" --seed "$seed" --redshift "$z" --output "$work/ics_s$seed" \
      --quiet --overwrite
    for axis in x y z; do
      run measure --input "$work/ics_s$seed.hdf5" --ngrid "$np" --interlace --dk "$dk" --kmax 0.06 \
        --rsd-axis "$axis" --multipoles 0,2,4 --cache-dir "$work/cache" \
        --output "$work/s${seed}_$axis.h5" --overwrite --quiet
    done
    rm -f "$work/ics_s$seed.hdf5"
  fi
  echo "done seed $seed" >&2
done
f=$("$bin" theory summary --z "$z" | awk '$1 == "f:" { print $2 }')
run theory bispectrum --rsd --from "$work/s1_z.h5" --output "$work/theory_b.h5" --overwrite > "$work/theory_b.log"

"$python" - "$work" "$seeds" "$f" <<'PY'
import sys, h5py, numpy as np
work, seeds, f = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
axes = "xyz"
def read(seed, axis):
    with h5py.File(f"{work}/s{seed}_{axis}.h5", "r") as h:
        p, b = h["power"], h["bispectrum"]
        return ({c: p[c][:] for c in ("k_eff", "P0", "P2", "P4")},
                {c: b[c][:] for c in ("i1", "i2", "i3", "k1_eff", "k2_eff", "k3_eff", "B0_1", "B2_1", "B2_2", "B2_3")})
runs = [[read(s, a) for a in axes] for s in range(1, seeds + 1)]

# 1. P2/P0 against Kaiser.
kaiser = (4 * f / 3 + 4 * f * f / 7) / (1 + 2 * f / 3 + f * f / 5)
k = runs[0][0][0]["k_eff"]
sel = k < 0.03
p0 = np.array([[r[0]["P0"][sel] for r in seed] for seed in runs])  # seed, axis, shell
p2 = np.array([[r[0]["P2"][sel] for r in seed] for seed in runs])
ratio = (p2.mean(axis=1) / p0.mean(axis=1))                        # per seed, the axes averaged
mean, err = ratio.mean(axis=0), ratio.std(axis=0, ddof=1) / np.sqrt(seeds)
print(f"f = {f:.5f}; Kaiser P2/P0 = {kaiser:.4f}; {seeds} seeds x 3 lines of sight\n")
print("| k (h/Mpc) | P2/P0 measured | against Kaiser |")
print("|---|---|---|")
for kk, m, e in zip(k[sel], mean, err):
    print(f"| {kk:.4f} | {m:.4f} ± {e:.4f} | {m / kaiser - 1:+.1%} |")
# All shells below 0.03 together, weighted by the mean P0 (the ratio of the summed multipoles).
pooled = p2.mean(axis=1).sum(axis=1) / p0.mean(axis=1).sum(axis=1)
print(f"| k < 0.03, pooled | {pooled.mean():.4f} ± {pooled.std(ddof=1) / np.sqrt(seeds):.4f} | "
      f"{pooled.mean() / kaiser - 1:+.1%} |\n")

# 2. B0 and B2 against tree-level redshift-space theory.
with h5py.File(f"{work}/theory_b.h5", "r") as h:
    t = {c: h["bispectrum"][c][:] for c in ("i1", "i2", "i3", "B0_1", "B2_1", "B2_2", "B2_3")}
b = runs[0][0][1]
assert all(np.array_equal(b[c], t[c]) for c in ("i1", "i2", "i3")), "theory rows differ from the measurement's"
sides = np.array([b["k1_eff"], b["k2_eff"], b["k3_eff"]])
small = sides.max(axis=0) < 0.05

# Gaussian errors of one line of sight: each seed's own B{l}_{j}_var_gauss along z (the measured
# anisotropic power on every leg, docs/conventions.md: Redshift space), averaged over the seeds.
def variance(col):
    values = []
    for s in range(1, seeds + 1):
        with h5py.File(f"{work}/s{s}_z.h5", "r") as h:
            values.append(h["bispectrum"][col + "_var_gauss"][:])
    return np.mean(values, axis=0)

rows = np.flatnonzero(small)
print(f"{rows.size} triangles with every side below 0.05 h/Mpc\n")
print("| multipole | chi²/dof, Gaussian errors (z only) | chi²/dof, errors from the seeds (x, y, z averaged) | median measured/theory |")
print("|---|---|---|---|")
for col, l, leg in (("B0_1", 0, 0), ("B2_1", 2, 0), ("B2_2", 2, 1), ("B2_3", 2, 2)):
    theory = t[col][rows]
    one_axis = np.array([seed[2][1][col][rows] for seed in runs])
    var = variance(col)[rows] / seeds
    chi2_g = np.sum((one_axis.mean(axis=0) - theory) ** 2 / var)
    per_seed = np.array([np.mean([r[1][col][rows] for r in seed], axis=0) for seed in runs])
    m, e = per_seed.mean(axis=0), per_seed.std(axis=0, ddof=1) / np.sqrt(seeds)
    chi2_s = np.sum(((m - theory) / e) ** 2)
    print(f"| {col} | {chi2_g / rows.size:.2f} | {chi2_s / rows.size:.2f} | {np.median(m / theory):.3f} |")
PY

#!/usr/bin/env bash
# The primordial templates on their own linear fields (docs/conventions.md: Initial conditions,
# Templates): for each template and seed, `bispec ics --template T --fnl +F/-F --mesh-out` makes the
# linear delta_L of both members, `bispec measure` measures each, `bispec theory bispectrum --from`
# gives B0 of the file's template at the effective triangles and, with --bin-average, B0_bin averaged
# over each bin's fundamental triangles, and bench/fnl_templates.py compares (B+ - B-)/2 with both:
# the inverse-variance weighted mean ratio over k < 0.1 h/Mpc, the shape sets against theory, the
# squeezed/equilateral ratio, (P+ - P-)/2 against 0, and each template's signal against the other
# templates' B0. It also checks the program's B0_bin against its own numpy sum of the same average.
# The numbers are in docs/development.md.
# Usage: bench/fnl_templates.sh [NP=64] [SEEDS=8] [RANKS=2] [BOX=1600] [FNL=100]
set -euo pipefail
cd "$(dirname "$0")/.."
np=${1:-64}
seeds=${2:-8}
ranks=${3:-2}
box=${4:-1600}
fnl=${5:-100}
bin=${BISPEC_BIN:-build/bin/bispec}
source scripts/mpi-flags.bash
source scripts/find-python.bash
find_python h5py,numpy || { echo "bench/fnl_templates.sh: needs python3 with h5py and numpy" >&2; exit 1; }
mpi_flags_for "$ranks"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() { mpirun "${mpi_flags[@]}" -np "$ranks" "$bin" "$@" --quiet; }
for template in local equilateral orthogonal; do
  for s in $(seq "$seeds"); do
    for sign in p m; do
      f=$fnl; [ "$sign" = m ] && f=-$fnl
      tag=$work/${template}_${s}_$sign
      run ics --particles "$np" --box "$box" --seed "$s" --fnl "$f" --template "$template" --redshift 0 \
        --output "${tag}_snap" --mesh-out "${tag}_lin.h5"
      run measure --input "${tag}_lin.h5" --cache-dir "$work/cache" --output "${tag}_bk.h5"
      rm -f "${tag}_snap.hdf5" "${tag}_lin.h5"
    done
  done
  run theory bispectrum --from "$work/${template}_1_p_bk.h5" --bin-average --output "$work/${template}_theory.h5"
  for other in local equilateral orthogonal; do
    run theory bispectrum --from "$work/${template}_1_p_bk.h5" --template "$other" \
      --output "$work/${template}_as_${other}.h5"
  done
done
# P_lin(k, z = 0) of the default cosmology for the bin-averaged B0 (M = sqrt(P_lin / P_phi)).
run theory power --z 0 --kmin 0.0005 --kmax 2 --nk 4000 --output "$work/power.txt"
echo "== ${np}^3 linear fields, box $box Mpc/h, fNL = +-$fnl, $seeds seeds"
"$python" bench/fnl_templates.py "$work" "$seeds" "$fnl"

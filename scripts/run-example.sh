#!/usr/bin/env bash
# The README's first command: builds bispec if needed, writes the built-in example snapshot (a
# Zel'dovich-displaced 64^3 lattice in a 1000 Mpc/h box) and measures P(k) and B for every closed
# triangle on a 128^3 CIC mesh with 2 MPI ranks. Results land in out/example/.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
if [ ! -x build/bin/bispec ]; then
  bash scripts/install-deps.sh
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j"$(nproc)" --target bispec
fi
mpi_flags=()
if [ "$(id -u)" -eq 0 ]; then mpi_flags+=(--allow-run-as-root); fi
ranks=${BISPEC_EXAMPLE_RANKS:-2}
if [ "$ranks" -gt "$(nproc)" ]; then mpi_flags+=(--oversubscribe); fi
out="$root/out/example"
mkdir -p "$out"

mpirun "${mpi_flags[@]}" -np "$ranks" build/bin/bispec example --output "$out/demo_snapshot" --overwrite
mpirun "${mpi_flags[@]}" -np "$ranks" build/bin/bispec measure \
  --input "$out/demo_snapshot.hdf5" --ngrid 128 --mas cic --interlace \
  --output "$out/bispectrum.h5" --text "$out/bispectrum.txt" --overwrite

echo
echo "Equilateral triangles (k in h/Mpc, B in (Mpc/h)^6):"
awk '/^# columns:/ {section++; next} /^#/ || NF == 0 {next}
     section == 1 && $1 == $2 && $2 == $3 {printf "  k1_eff = %.4f   B = %12.5e   Q = %7.4f   N_tri = %d\n", $7, $12, $14, $11}' \
  "$out/bispectrum.txt" | head -12
echo "Full results: $out/bispectrum.h5 (and bispectrum.txt)"

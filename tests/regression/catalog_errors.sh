#!/usr/bin/env bash
# End-to-end behaviour of `bispec measure` on catalogues (docs/inputs.md), as a plain process and at
# 1 and 2 ranks: each bad catalogue must end every rank within 20 s with one `bispec:` line naming
# the file and the problem, and leave the run directory unchanged (the harness's check). A Gadget-4
# group catalogue with a mass cut, and the same objects as text and .npy, must measure at 1 and 2
# ranks to the same table.
# Usage: bash catalog_errors.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

# Python with numpy and h5py writes the files.
if ! find_python numpy h5py; then
  echo "FAIL: no python3 with numpy and h5py to write the catalogues (scripts/install-deps.sh installs them)"
  exit 1
fi

"$python" - <<'PY'
import h5py
import numpy as np

rng = np.random.default_rng(5)
n = 3000
pos = rng.uniform(0, 100, size=(n, 3))
mass = 10 ** rng.uniform(-1, 3, size=n)  # in 10^10 M_sun/h

# A Gadget-4 group catalogue in two pieces, Gadget-4's names, kpc/h, a Header with nothing else.
half = n // 2
for k, part in enumerate([slice(0, half), slice(half, n)]):
    with h5py.File(f"fof_subhalo_tab_009.{k}.hdf5", "w") as f:
        h = f.create_group("Header")
        h.attrs["BoxSize"] = 100000.0
        h.attrs["Time"] = 1.0
        h.attrs["Redshift"] = 2.2e-16
        h.attrs["NumFiles"] = np.int32(2)
        count = part.stop - part.start
        h.attrs["Ngroups_ThisFile"] = np.int64(count)
        h.attrs["Ngroups_Total"] = np.int64(n)
        h.attrs["Nsubhalos_ThisFile"] = np.int64(0)
        h.attrs["Nsubhalos_Total"] = np.int64(0)
        h.attrs["Nids_ThisFile"] = np.int64(10 * count)
        h.attrs["Nids_Total"] = np.int64(10 * n)
        p = f.create_group("Parameters")
        p.attrs["UnitLength_in_cm"] = 3.085678e21
        p.attrs["UnitMass_in_g"] = 1.989e43
        p.attrs["HubbleParam"] = 0.6774
        g = f.create_group("Group")
        g["GroupPos"] = (pos[part] * 1000).astype(np.float32)
        g["GroupMass"] = mass[part].astype(np.float32)
        g["GroupVel"] = np.zeros((count, 3), np.float32)

# The objects with M >= 1e12 M_sun/h, weighted by mass, as text and .npy: the values the catalogue
# holds (float32 kpc/h and 10^10 M_sun/h) in Mpc/h and M_sun/h.
stored_pos = (pos * 1000).astype(np.float32).astype(np.float64) / 1000
stored_mass = mass.astype(np.float32).astype(np.float64) * 1e10
keep = stored_mass >= 1e12
table = np.column_stack([stored_pos[keep], stored_mass[keep]])
np.savetxt("halos.txt", table, header="x y z w")
np.save("halos.npy", table)
np.save("halos_f32_fortran.npy", np.asfortranarray(table.astype(np.float32)))

with open("nan.txt", "w") as f:
    f.write("1 2 3\n4 nan 6\n")
with open("negative.txt", "w") as f:
    f.write("1 2 3 1.5\n4 5 6 -2\n")
with open("columns.txt", "w") as f:
    f.write("# x y z\n1 2 3\n4 5 6\n7 8\n")
np.save("inf.npy", np.array([[1.0, 2.0, np.inf], [1.0, 2.0, 3.0]]))
np.save("shape.npy", np.ones((10, 2)))
np.save("dtype.npy", np.ones((10, 3), dtype=np.int64))
np.save("negative.npy", np.array([[1.0, 2.0, 3.0, -1.0]]))
with h5py.File("named.h5", "w") as f:
    f.attrs["BoxSize"] = 100.0
    f["Pos"] = pos
    f["Mass"] = mass
PY

printf 'previous result, must survive\n' > kept.h5

for launch in plain 1 2; do
  check "$launch" "NaN position in text" "nan.txt" --input nan.txt --box 100 --ngrid 16 --output bk.h5
  check "$launch" "infinite position in .npy" "inf.npy" --input inf.npy --box 100 --ngrid 16 --output bk.h5
  check "$launch" "negative weight in text" "negative.txt" --input negative.txt --box 100 --ngrid 16 --output bk.h5
  check "$launch" "negative weight in .npy" "negative.npy" --input negative.npy --box 100 --ngrid 16 --output bk.h5
  check "$launch" "no groups left after the mass cut" "no objects left after the mass cut" \
    --input fof_subhalo_tab_009 --mass-min 1e20 --ngrid 16 --output bk.h5
  check "$launch" "column that does not exist" "no dataset Position" \
    --input named.h5 --columns position=Position,weight=Mass --ngrid 16 --output bk.h5
  check "$launch" "text line with the wrong number of columns" "line 4 has 2 columns" \
    --input columns.txt --box 100 --ngrid 16 --output bk.h5
  check "$launch" ".npy of the wrong shape" "shape (10, 2)" --input shape.npy --box 100 --ngrid 16 --output bk.h5
  check "$launch" ".npy of the wrong dtype" "'<i8' is not float32 or float64" \
    --input dtype.npy --box 100 --ngrid 16 --output bk.h5
  check "$launch" "text without --box" "--box" --input halos.txt --ngrid 16 --output bk.h5
  check "$launch" "mass cut on a snapshot-less table" "--mass-min" \
    --input halos.npy --box 100 --mass-min 1e12 --ngrid 16 --output bk.h5
  check "$launch" "negative mass cut of the second input" "--mass-min2" \
    --input halos.npy --box 100 --input2 fof_subhalo_tab_009 --mass-min2 -1 --ngrid 16 --output bk.h5
  check "$launch" "no halos left after the second input's mass cut" "no objects left after the mass cut" \
    --input halos.npy --box 100 --input2 fof_subhalo_tab_009 --mass-min2 1e20 --ngrid 16 --output bk.h5
  check "$launch" "valid catalogue, existing output" "kept.h5" \
    --input fof_subhalo_tab_009 --mass-min 1e12 --ngrid 16 --output kept.h5
done

# Positive control: the cut catalogue, mass-weighted, and the same objects as text and .npy (float64
# and float32 Fortran order) measure at 1 and 2 ranks to the same rows.
rows() { grep -v '^#' "$1" | awk 'NF { for (i = 1; i <= NF; ++i) printf "%.5g ", $i; print "" }'; }
reference=""
for input in fof_subhalo_tab_009.1.hdf5 halos.txt halos.npy halos_f32_fortran.npy; do
  if [ "$input" = fof_subhalo_tab_009.1.hdf5 ]; then selection=(--mass-min 1e12); else selection=(--box 100); fi
  for ranks in 1 2; do
    out="ok_${input//./_}_$ranks"
    if timeout 60 "$mpiexec" "${mpiexec_flags[@]}" -np "$ranks" "$bispec" measure --quiet --input "$input" \
         "${selection[@]}" --weight mass --ngrid 16 --output "$out.h5" --text "$out.txt" \
         > "$work/logs/ok" 2>&1 && [ -s "$out.h5" ]; then
      table=$(rows "$out.txt")
      if [ -z "$reference" ]; then reference=$table; fi
      if [ -n "$table" ] && [ "$table" = "$reference" ]; then
        pass "[$ranks] $input measured, same rows as the group catalogue at 1 rank"
      else
        fail "[$ranks] $input measured, but its rows differ from the group catalogue's"
        diff <(echo "$reference") <(echo "$table") | head -4
      fi
    else
      fail "[$ranks] $input did not measure"; cat "$work/logs/ok"
    fi
  done
done

finish catalog_errors

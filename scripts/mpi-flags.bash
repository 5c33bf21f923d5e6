# Sourced by the scripts and benchmarks that start `mpirun` themselves:
#   source scripts/mpi-flags.bash
#   mpi_flags_for RANKS      # sets the array mpi_flags
#   mpirun "${mpi_flags[@]}" -np RANKS ...
# Open MPI refuses to start as root without --allow-run-as-root, and refuses more ranks than cores
# without --oversubscribe; each flag is added only when it is needed, and only for Open MPI (MPICH's
# mpirun knows neither).
mpi_flags_for() {
  local ranks=$1
  mpi_flags=()
  mpirun --version 2>&1 | grep -q -E 'Open MPI|OpenRTE' || return 0
  [ "$(id -u)" -ne 0 ] || mpi_flags+=(--allow-run-as-root)
  [ "$ranks" -le "$(nproc)" ] || mpi_flags+=(--oversubscribe)
}

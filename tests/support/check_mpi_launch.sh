#!/usr/bin/env bash
# Every test registered in this build that starts MPI ranks does so with the flags that this MPI
# and this user need: as root, Open MPI's mpiexec refuses to start without --allow-run-as-root, and
# more ranks than cores need --oversubscribe. A test either starts MPIEXEC itself (then MPIEXEC is
# its command and the flags follow it) or hands a script the build's launcher, bispec-mpiexec,
# which adds them; a script handed the bare MPIEXEC would start ranks without them.
# Usage: check_mpi_launch.sh CTEST BUILD_DIR LAUNCHER  (MPIEXEC is read from BUILD_DIR's CMake cache)
set -uo pipefail
ctest=$1 build=$2 launcher=$3
mpiexec=$(sed -n 's/^MPIEXEC_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt")
[ -n "$mpiexec" ] || { echo "check_mpi_launch: no MPIEXEC_EXECUTABLE in $build/CMakeCache.txt"; exit 1; }

needed=()
if "$mpiexec" --version 2>&1 | grep -q -E 'Open MPI|OpenRTE'; then
  [ "$(id -u)" -ne 0 ] || needed+=(--allow-run-as-root)
  needed+=(--oversubscribe)  # the 3-rank tests run on machines with fewer cores
fi

python=""
for candidate in python3 /usr/bin/python3; do
  if command -v "$candidate" > /dev/null; then python=$candidate; break; fi
done
[ -n "$python" ] || { echo "check_mpi_launch: no python3 to read ctest's JSON"; exit 1; }

"$ctest" --test-dir "$build" --show-only=json-v1 > "$build/registered_tests.json" || exit 1
"$python" - "$build/registered_tests.json" "$mpiexec" "$launcher" "${needed[@]}" <<'PY'
import json, os, sys

tests_file, mpiexec, launcher, *needed = sys.argv[1:]
real = os.path.realpath
bare = {real(mpiexec), "mpiexec", "mpirun"}
problems, checked = [], 0
for test in json.load(open(tests_file))["tests"]:
    command = test.get("command") or []
    name = test["name"]
    starts = [i for i, word in enumerate(command) if real(word) in bare or os.path.basename(word) in ("mpiexec", "mpirun")]
    if not starts:
        continue
    checked += 1
    if starts != [0]:
        problems.append(f"{name}: hands the bare MPI launcher to {command[0]} (pass {launcher} instead)")
        continue
    missing = [flag for flag in needed if flag not in command]
    if missing:
        problems.append(f"{name}: starts {command[0]} without {' '.join(missing)}")
text = open(launcher).read()
missing = [flag for flag in needed if flag not in text]
if missing:
    problems.append(f"{launcher}: does not add {' '.join(missing)}")
for line in problems:
    print("FAIL " + line)
print(f"check_mpi_launch: {checked} tests start MPI themselves; needed flags: {' '.join(needed) or 'none'}")
sys.exit(1 if problems else 0)
PY
status=$?
# The launcher really starts two ranks as this user.
if ! out=$("$launcher" -np 2 /bin/true 2>&1); then
  echo "FAIL $launcher -np 2 /bin/true: $out"
  status=1
fi
[ "$status" -eq 0 ] && echo "check_mpi_launch: all MPI tests start with the needed flags"
exit "$status"

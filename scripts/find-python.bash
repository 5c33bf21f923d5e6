# Sourced by the scripts, benchmarks and end-to-end tests that run Python:
#   source scripts/find-python.bash
#   find_python MODULE...    # sets $python, or "" and returns 1
# $python is the first of python3 and Debian's /usr/bin/python3 that imports every MODULE: a pyenv or
# conda python3 earlier in PATH does not see Debian's python3-* packages, which
# scripts/install-deps.sh installs.
find_python() {
  local modules candidate
  modules=$(IFS=,; echo "$*")
  python=""
  for candidate in ${PYTHON:-} python3 /usr/bin/python3; do
    if command -v "$candidate" > /dev/null && "$candidate" -c "import $modules" > /dev/null 2>&1; then
      python=$candidate
      return 0
    fi
  done
  return 1
}

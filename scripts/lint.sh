#!/usr/bin/env bash
# make lint: catkin_lint, C++ formatting (clang-format, check only), Python (flake8) and function size (lizard).
# Every check runs; the ones that failed are named at the end and the exit status is 1 if any did.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
# lizard is not in Debian: a pinned version from PyPI in a venv of the system Python.
venv="${LINT_VENV:-$root/.build/lint-venv}"
lizard_version=1.26.2
if [[ "$("$venv/bin/lizard" --version 2>/dev/null)" != "$lizard_version" ]]; then
  echo "lint: installing lizard $lizard_version into $venv"
  /usr/bin/python3 -m venv "$venv" && "$venv/bin/pip" install --quiet "lizard==$lizard_version" || exit 1
fi

failed=()
check() {
  local name=$1
  shift
  echo "== $name"
  "$@" || failed+=("$name")
}

# Ignored on purpose: the scripts/ tools are run from the checkout, not installed (uninstalled_script); the
# core's public headers include PCL, OpenCV and OMPL, whose include directories Debian's packages give as paths,
# not imported targets (external_interface_path).
check catkin_lint catkin_lint --strict --skip-path .build --ignore uninstalled_script --ignore external_interface_path .
check clang-format scripts/format_cpp.sh --check
# The cfg files are Python too (dynamic_reconfigure generators); setup.cfg holds flake8's settings.
check flake8 flake8 . cfg/*.cfg
# No function over 80 lines or of cyclomatic complexity 25; the dpn tool's command parsers are exempt.
check lizard "$venv/bin/lizard" -l cpp -L 80 -C 25 -w -x 'src/tools/*' src include test bench

if [[ ${#failed[@]} -gt 0 ]]; then
  echo "lint: FAILED: ${failed[*]}"
  exit 1
fi
echo "lint: passed (catkin_lint, clang-format, flake8, lizard)"

#!/usr/bin/env bash
# Installs the Debian packages listed in system_packages.txt (or the list file given as $1) that are not
# installed yet. Runs apt-get update first only when something is missing (a new machine finds nothing before it).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
list="${1:-$here/system_packages.txt}"
mapfile -t wanted < <(grep -v '^\s*#' "$list" | grep -v '^\s*$')
missing=()
for p in "${wanted[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0
echo "setup: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
sudo=""
[[ $(id -u) -ne 0 ]] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"

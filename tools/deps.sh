#!/bin/sh
# deps.sh -- make sure the Debian packages snowdem needs are installed.
# Installs them with apt-get when run as root (or through sudo without a
# password); otherwise prints the exact command to run and fails.
#   deps.sh        what `make` and `make test` need (libjansson-dev: JSON;
#                  libxml2-dev: CAAML snow profiles; parallel: the GNU parallel
#                  test of emitted sweeps)
#   deps.sh slurm  those, and slurm-wlm and munge for `make test-slurm`
#   deps.sh paraview  those, and paraview and python3-paraview (about 1 GB)
#                  for `make test-paraview`
#   deps.sh fuzz   those, and afl++ (afl-fuzz, afl-clang-fast) for `make fuzz`
set -u
PKGS="build-essential libgsl-dev libinih-dev libcmocka-dev gnuplot-nox libjansson-dev libxml2-dev pkg-config parallel"
[ "${1:-}" = slurm ] && PKGS="$PKGS slurm-wlm munge"
[ "${1:-}" = paraview ] && PKGS="$PKGS paraview python3-paraview"
[ "${1:-}" = fuzz ] && PKGS="$PKGS afl++"
missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "snowdem: missing Debian packages:$missing" >&2
if [ "$(id -u)" = 0 ]; then SUDO=""
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then SUDO="sudo -n"
else
    echo "snowdem: run:  sudo apt-get update && sudo apt-get install -y$missing" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q >/dev/null || true
$SUDO apt-get install -y -q $missing >/dev/null || {
    echo "snowdem: apt-get install failed; run: apt-get install -y$missing" >&2; exit 1; }
echo "snowdem: installed$missing" >&2

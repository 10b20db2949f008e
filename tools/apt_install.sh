#!/usr/bin/env bash
# Installs the Debian packages named that are missing (none missing: does nothing).
#   bash tools/apt_install.sh PKG...
# Runs apt-get as root, or through sudo; refreshes the package lists first when they are
# older than an hour (or when an install from older lists fails), and waits up to 5 min for
# the dpkg lock, which another install (a parallel ctest job) may hold. Exits 1, saying why,
# when the packages cannot be installed (not root and no sudo, no apt-get, no network).
# Used by tools/setup.sh, tools/test.sh and the tests that need a package of their own.
set -euo pipefail
missing=()
for p in "$@"; do
  dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

say() { echo "apt_install: $*" >&2; }
command -v apt-get > /dev/null || { say "no apt-get to install ${missing[*]}"; exit 1; }
if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo > /dev/null && sudo -n true 2> /dev/null; then
  sudo=(sudo -n)
else
  say "${missing[*]} missing, and this is uid $(id -u) without sudo: install them as root"
  exit 1
fi
apt=("${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=300)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
update() { "${apt[@]}" update -qq > "$log" 2>&1 || say "apt-get update failed: $(tail -n 1 "$log")"; }
install() { "${apt[@]}" install -y -qq --no-install-recommends "${missing[@]}" > "$log" 2>&1; }

say "installing ${missing[*]}"
fresh=$(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' -mmin -60 2> /dev/null | head -n 1)
[ -n "$fresh" ] || update
install && exit 0
[ -z "$fresh" ] || { update; install && exit 0; }
say "apt-get install ${missing[*]} failed (no network, or no such package): $(tail -n 1 "$log")"
exit 1

#!/usr/bin/env bash
# Installs what the workspace needs on Debian 12 (as root, or with sudo): the Debian ROS 1
# packages listed in scripts/apt-packages.txt and a venv (.venv) over Debian's python with the
# pinned scripts/requirements.txt. Idempotent: with nothing missing it only checks, in seconds.
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${SPRING_VENV:-$root/.venv}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"

mapfile -t wanted < <(grep -v '^\s*#' "$root/scripts/apt-packages.txt" | sed '/^\s*$/d')
missing=()
for pkg in "${wanted[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] apt: installing ${#missing[@]} packages: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -x "$venv/bin/python3" ]; then
  echo "[setup] creating venv $venv over /usr/bin/python3 (system site packages: Debian's ROS)"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
stamp="$venv/.requirements.sha256"
want=$(sha256sum "$root/scripts/requirements.txt" | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "[setup] pip: installing scripts/requirements.txt into $venv"
  "$venv/bin/python3" -m pip install -q --disable-pip-version-check -r "$root/scripts/requirements.txt"
  echo "$want" > "$stamp"
fi

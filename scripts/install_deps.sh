#!/usr/bin/env bash
# Installs the Debian packages smf needs, only those missing. Idempotent; needs root or sudo.
set -euo pipefail
packages=(build-essential cmake libeigen3-dev doctest-dev libtinyobjloader-dev nlohmann-json3-dev
          libspectra-dev libsuitesparse-dev libassimp-dev assimp-testmodels)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "smf: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Debian packages the project needs beyond Python: a virtual screen with Mesa's OpenGL for
# the 3D views in tests, the xcb libraries Qt's platform plugin loads, and poppler for
# looking at exported PDFs. Installs only what is missing, and only when run as root.
set -euo pipefail
pkgs=(xvfb xauth libgl1-mesa-dri libegl1 libgl1 libglx-mesa0 libxkbcommon-x11-0 libxcb-cursor0
      libxcb-icccm4 libxcb-keysyms1 libxcb-image0 libxcb-render-util0 libxcb-xinerama0
      libxcb-shape0 libxcb-randr0 libxcb-xkb1 libxcb-xfixes0 libdbus-1-3 libfontconfig1
      poppler-utils python3-venv)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
if [ "$(id -u)" -ne 0 ]; then
  echo "Missing Debian packages: ${missing[*]}" >&2
  echo "Install them with: sudo apt-get install ${missing[*]}" >&2
  exit 1
fi
echo "Installing Debian packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

#!/usr/bin/env bash
# Installs the unpacked one-folder build for the current user: the program under
# ~/.local/opt/reconfig-gui, a launcher in ~/.local/bin, the desktop entry, icons and
# AppStream metadata under ~/.local/share. Run it from the unpacked folder.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
prefix="${PREFIX:-$HOME/.local}"
mkdir -p "$prefix/opt" "$prefix/bin"
rm -rf "$prefix/opt/reconfig-gui"
cp -r "$here" "$prefix/opt/reconfig-gui"
ln -sf "$prefix/opt/reconfig-gui/reconfig-gui" "$prefix/bin/reconfig-gui"
cp -r "$here/share/." "$prefix/share/"
sed -i "s|^Exec=reconfig-gui|Exec=$prefix/bin/reconfig-gui|" "$prefix/share/applications/io.github.reconfig.Reconfig.desktop"
command -v update-desktop-database >/dev/null && update-desktop-database "$prefix/share/applications" || true
echo "installed: run reconfig-gui, or find Reconfig in the applications menu"

#!/usr/bin/env bash
# Installs the unpacked one-folder build for the current user: the program under
# ~/.local/opt/reconfig-gui, a launcher in ~/.local/bin, the desktop entry, icons and
# AppStream metadata under ~/.local/share. Run it from the unpacked folder.
#   PREFIX=/some/where ./install.sh     install elsewhere (default: ~/.local)
#   ./install.sh --uninstall            remove what it installed
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
prefix="${PREFIX:-$HOME/.local}"
id=io.github.reconfig.Reconfig

if [ "${1:-}" = "--uninstall" ]; then
  rm -rf "$prefix/opt/reconfig-gui" "$prefix/bin/reconfig-gui" \
    "$prefix/share/applications/$id.desktop" "$prefix/share/metainfo/$id.metainfo.xml"
  rm -f "$prefix"/share/icons/hicolor/*/apps/$id.png "$prefix/share/icons/hicolor/scalable/apps/$id.svg"
  echo "removed reconfig-gui from $prefix"
  exit 0
fi

mkdir -p "$prefix/opt" "$prefix/bin" "$prefix/share"
if [ "$here" != "$prefix/opt/reconfig-gui" ]; then
  rm -rf "$prefix/opt/reconfig-gui"
  cp -a "$here" "$prefix/opt/reconfig-gui"
fi
ln -sf "$prefix/opt/reconfig-gui/reconfig-gui" "$prefix/bin/reconfig-gui"
cp -r "$here/share/." "$prefix/share/"
sed -i "s|^Exec=reconfig-gui|Exec=$prefix/bin/reconfig-gui|" "$prefix/share/applications/$id.desktop"
command -v update-desktop-database >/dev/null && update-desktop-database "$prefix/share/applications" || true
command -v gtk-update-icon-cache >/dev/null && gtk-update-icon-cache -q -t "$prefix/share/icons/hicolor" || true
echo "installed: run $prefix/bin/reconfig-gui, or find Reconfig in the applications menu"
echo "check it with: $prefix/bin/reconfig-gui --selftest"

#!/usr/bin/env bash
# Builds the one-folder desktop application into packaging/dist/reconfig-gui/ and a
# tarball beside it. Called by `make package`; uses the project's .venv with the pinned
# build requirements.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
"$PY" -m pip install -q -r packaging/requirements-build.txt
"$PY" -m pip install -q --no-deps -e .
"$PY" -m PyInstaller --noconfirm --log-level WARN \
  --distpath packaging/dist --workpath packaging/build packaging/reconfig.spec
app=packaging/dist/reconfig-gui
# Desktop integration files travel with the build, for install.sh.
mkdir -p "$app/share/applications" "$app/share/metainfo"
cp packaging/io.github.reconfig.Reconfig.desktop "$app/share/applications/"
cp packaging/io.github.reconfig.Reconfig.metainfo.xml "$app/share/metainfo/"
for s in 16 24 32 48 64 128 256 512; do
  mkdir -p "$app/share/icons/hicolor/${s}x${s}/apps"
  cp "resources/icons/app/reconfig-$s.png" "$app/share/icons/hicolor/${s}x${s}/apps/io.github.reconfig.Reconfig.png"
done
mkdir -p "$app/share/icons/hicolor/scalable/apps"
cp resources/icons/app/reconfig.svg "$app/share/icons/hicolor/scalable/apps/io.github.reconfig.Reconfig.svg"
cp packaging/install.sh "$app/"
tar -C packaging/dist -czf packaging/dist/reconfig-gui-linux-$(uname -m).tar.gz reconfig-gui
echo "built $app ($(du -sh "$app" | cut -f1)); tarball in packaging/dist/"

#!/usr/bin/env bash
# Builds the one-folder desktop application into packaging/dist/reconfig-gui/ and a
# tarball beside it. Called by `make package` and by tests/packaging/test_packaging.py.
#
#   PY=...            the Python to build with (default: the project's .venv)
#   DISTPATH=...      where the application folder goes (default: packaging/dist)
#   WORKPATH=...      PyInstaller's cache; keep it to make rebuilds faster (default: packaging/build)
#   TARBALL=0         skip the .tar.gz (the test does not need it)
#
# The pinned build requirements are installed only when the venv differs from them.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
DISTPATH=${DISTPATH:-packaging/dist}
WORKPATH=${WORKPATH:-packaging/build}
TARBALL=${TARBALL:-1}
start=$(date +%s)

if ! "$PY" - packaging/requirements-build.txt <<'PYEOF'
import importlib.metadata as md, sys
bad = []
for line in open(sys.argv[1]):
    line = line.split("#")[0].strip()
    if line:
        name, version = line.split("==")
        try:
            have = md.version(name)
        except md.PackageNotFoundError:
            have = None
        if have != version:
            bad.append(f"{name} {have or 'missing'} (want {version})")
if bad:
    print("build requirements differ: " + ", ".join(bad))
    sys.exit(1)
PYEOF
then
  "$PY" -m pip install -q -r packaging/requirements-build.txt
fi

"$PY" -m PyInstaller --noconfirm --log-level WARN \
  --distpath "$DISTPATH" --workpath "$WORKPATH" packaging/reconfig.spec

app="$DISTPATH/reconfig-gui"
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

if [ "$TARBALL" != 0 ]; then
  tarball="$DISTPATH/reconfig-gui-linux-$(uname -m).tar.gz"
  tar -C "$DISTPATH" -czf "$tarball" reconfig-gui
  echo "tarball: $tarball ($(du -sh "$tarball" | cut -f1))"
fi
echo "built $app ($(du -sh "$app" | cut -f1)) in $(( $(date +%s) - start )) s"

#!/usr/bin/env bash
# Packaging: `cpack -G DEB` on this build makes a .deb with its dependencies declared; unpacked into a temporary
# root (dpkg -x), it holds the binary, the examples, the desktop entry, the icon and the man page, and the
# installed binary renders an installed example.
# Usage: test_package.sh SIMPLICIA SOURCE_DIR WORK_DIR
set -u
bin=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
failures=0
passes=0
pass() { passes=$((passes + 1)); }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
build=$(cd "$(dirname "$bin")/../.." && pwd)

if ! (cd "$work" && cpack --config "$build/CPackConfig.cmake" -G DEB -B "$work/pkg") >"$work/cpack.log" 2>&1; then
    echo "FAIL: cpack -G DEB failed:"
    tail -30 "$work/cpack.log"
    exit 1
fi
deb=$(ls "$work"/pkg/simplicia_*.deb 2>/dev/null | head -1)
if [ -z "$deb" ]; then
    echo "FAIL: no .deb in $work/pkg"
    exit 1
fi
echo "test_package: built $deb ($(du -h "$deb" | cut -f1))"
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libopenimageio libavcodec libavformat libegl-mesa0 libgl1-mesa-dri libc6 libstdc++6; do
    case "$depends" in *"$lib"*) pass ;; *) fail "Depends lacks $lib: $depends" ;; esac
done

root="$work/root"
dpkg -x "$deb" "$root"
for f in usr/bin/simplicia usr/share/applications/simplicia.desktop usr/share/icons/hicolor/256x256/apps/simplicia.png \
    usr/share/man/man1/simplicia.1 usr/share/simplicia/examples/hopper_caricature.simplicia.json \
    usr/share/simplicia/examples/faces/grace_hopper.jpg usr/share/doc/simplicia/project-format.md; do
    [ -s "$root/$f" ] && pass || fail "the package lacks $f"
done
grep -q '^Exec=simplicia edit' "$root/usr/share/applications/simplicia.desktop" && pass || fail "desktop entry lacks Exec"
if command -v man >/dev/null; then
    man -l "$root/usr/share/man/man1/simplicia.1" 2>/dev/null | grep -q "render" && pass || fail "man page does not format"
fi

# The installed binary renders an installed example (from another folder: nothing depends on the build tree).
installed="$root/usr/bin/simplicia"
cd "$work"
"$installed" --version | grep -q "simplicia" && pass || fail "installed binary: --version"
if "$installed" render "$root/usr/share/simplicia/examples/hopper_caricature.simplicia.json" -o "$work/hopper.png" \
    --backend cpu --quiet && [ -s "$work/hopper.png" ]; then
    pass
else
    fail "the installed binary did not render the installed example"
fi
"$installed" info "$root/usr/share/simplicia/examples/hopper_animated.simplicia.json" >/dev/null && pass ||
    fail "installed binary: info on an installed example"

echo "test_package: $passes passed, $failures failed"
[ "$failures" -eq 0 ]

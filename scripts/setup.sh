#!/usr/bin/env bash
# Installs the Debian 12 packages Simplicia needs to build, test and run.
# Safe to run twice: it installs only what is missing, and asks apt only then.
set -euo pipefail

packages=(
    # toolchain
    build-essential cmake pkg-config clang-format-14
    # core
    libglm-dev libopenimageio-dev openimageio-tools nlohmann-json3-dev libcli11-dev
    # tests and benchmarks
    libgtest-dev libgmock-dev libbenchmark-dev
    # GL: headless EGL on Mesa, windowed GLFW
    libegl-dev libgl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri libgbm1 libglfw3-dev
    # editor
    libimgui-dev libx11-dev xvfb xauth xdotool imagemagick xclip
    # video
    libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libavfilter-dev ffmpeg
    # release quality: fuzzing (AFL++), packaging (dpkg-shlibdeps for cpack's DEB dependencies), man page check
    afl++ dpkg-dev file man-db
    # faces: HOG detector (headers) and the 68-point landmark model, loaded at run time
    libdlib-dev libdlib-data
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#packages[@]} packages present"
    exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"

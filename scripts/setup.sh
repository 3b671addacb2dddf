#!/usr/bin/env bash
# Installs the system packages the tests need on a fresh Debian 12 machine (as root):
# Mesa's Vulkan driver (lavapipe) for the GPU tests, Xvfb and the X libraries winit opens
# for the viewer test. Without root it says what is missing; those tests then skip loudly
# (or fail, with ILUMINA_REQUIRE_GPU=1 as CI sets it).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
need=()
for package in mesa-vulkan-drivers libvulkan1 xvfb xauth libxkbcommon0 libxkbcommon-x11-0 \
               libx11-6 libx11-xcb1 libxcursor1 libxi6 libxrandr2; do
    dpkg -s "$package" >/dev/null 2>&1 || need+=("$package")
done
if ((${#need[@]} == 0)); then
    exit 0
fi
if [[ "$(id -u)" -ne 0 ]]; then
    echo "setup: missing packages (install them for the GPU and viewer tests): ${need[*]}" >&2
    exit 0
fi
apt-get update -q
apt-get install -y -q --no-install-recommends "${need[@]}"

#!/usr/bin/env bash
# Installs what the tests need on a fresh Debian 12 machine (as root): Mesa's Vulkan driver
# (lavapipe) for the GPU tests, Xvfb, xdotool (real input events) and the X libraries winit
# opens for the viewer tests,
# Mesa's OpenGL and the Python packages the lesson's own programs need (glfw, PyOpenGL,
# numpy, pillow) for the lesson parity test. Without root it says what is missing; those
# tests then skip loudly (or fail, with ILUMINA_REQUIRE_GPU=1 and ILUMINA_REQUIRE_LESSON=1
# as CI sets them).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
need=()
for package in mesa-vulkan-drivers libvulkan1 xvfb xauth xdotool libxkbcommon0 libxkbcommon-x11-0 \
               libx11-6 libx11-xcb1 libxcursor1 libxi6 libxrandr2 \
               libgl1 libglx-mesa0 libgl1-mesa-dri; do
    dpkg -s "$package" >/dev/null 2>&1 || need+=("$package")
done
if ((${#need[@]} > 0)); then
    if [[ "$(id -u)" -ne 0 ]]; then
        echo "setup: missing packages (install them for the GPU, viewer and lesson tests): ${need[*]}" >&2
    else
        apt-get update -q
        apt-get install -y -q --no-install-recommends "${need[@]}"
    fi
fi
# The lesson's programs (tests/lesson/grafica) need these Python packages.
if ! python3 -c "import glfw, OpenGL.GL, numpy, PIL" >/dev/null 2>&1; then
    python3 -m pip install -q glfw PyOpenGL numpy pillow \
        || python3 -m pip install -q --break-system-packages glfw PyOpenGL numpy pillow \
        || echo "setup: cannot install glfw PyOpenGL numpy pillow (the lesson parity test needs them)" >&2
fi

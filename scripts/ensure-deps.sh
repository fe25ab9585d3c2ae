#!/usr/bin/env bash
# Installs the system packages vfbench needs (Debian 12), only those missing. Idempotent and
# quiet when everything is there. Needs root (or sudo) only when something is missing.
set -euo pipefail

PACKAGES=(
  libmujoco-dev    # MuJoCo 2.2.2: headers in /usr/include/mujoco, libmujoco.so.2.2.2
  libosmesa6-dev   # off-screen software OpenGL context for rendering
  libopencv-dev    # OpenCV 4.6 for the detector (opencv crate)
  clang            # the opencv crate's build script and bindgen need libclang
  libclang-dev
  pkg-config
  lld              # LLVM's linker (.cargo/config.toml): links the large binaries in 2/3 of GNU ld's time
  fonts-dejavu-core  # DejaVu Sans for the labels of the study's figures
  chromium         # the browser test of `vfbench play` (play/tests/browser.py), headless
  chromium-driver  # … driven through chromedriver (W3C WebDriver)
)

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if ((${#missing[@]})); then
  echo "vfbench: installing missing system packages: ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null; then SUDO="sudo"; else
      echo "vfbench: need root to install ${missing[*]} (apt-get)" >&2; exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if ! command -v cargo >/dev/null; then
  echo "vfbench: cargo (Rust >= 1.95) is required and was not found on PATH" >&2
  exit 1
fi
if ! cargo clippy --version >/dev/null 2>&1; then
  echo "vfbench: cargo clippy is required by the tests (rustup component add clippy)" >&2
  exit 1
fi

#!/usr/bin/env bash
# The wgpu parity tests (tests/wgpu_parity.rs) on Mesa's lavapipe, the software Vulkan driver:
# every network's training step (forward, backward, one Adam step) on wgpu against NdArray, on a
# machine without a GPU. Installs the driver from Debian's packages (as root, or through sudo),
# forces it, checks that the Vulkan device is llvmpipe and no other, then runs the ignored tests,
# which assert that wgpu's adapter is that device on Vulkan and print every network's largest
# differences. Builds in its own target folder (CARGO_TARGET_DIR, default target-wgpu: the wgpu
# stack adds 30 min or more cold on two cores).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(mesa-vulkan-drivers vulkan-tools)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" \
    || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
fi

icd=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
if [ ! -f "$icd" ]; then
  echo "error: no lavapipe driver at $icd" >&2
  exit 1
fi
# Only lavapipe's driver for the Vulkan loader (VK_DRIVER_FILES is the newer loaders' name).
export VK_ICD_FILENAMES="$icd" VK_DRIVER_FILES="$icd"
# Right after the install the loader has once found no driver; it finds it a moment later.
for attempt in 1 2 3; do
  summary=$(vulkaninfo --summary 2>&1) && break
  if [ "$attempt" -eq 3 ]; then
    echo "$summary" >&2
    echo "error: vulkaninfo found no Vulkan device" >&2
    exit 1
  fi
  sleep 2
done
# Here-strings, not pipes: under pipefail an early `grep -q` would fail the pipe's echo.
devices=$(grep -E '^\s*deviceName' <<<"$summary" || true)
echo "Vulkan devices:"
echo "$devices"
if [ -z "$devices" ] || grep -viq llvmpipe <<<"$devices" \
  || ! grep -q DRIVER_ID_MESA_LLVMPIPE <<<"$summary"; then
  echo "error: the Vulkan devices are not lavapipe's llvmpipe alone" >&2
  exit 1
fi
echo "Vulkan driver: $(grep -m 1 driverInfo <<<"$summary" | sed 's/^.*=\s*//')" \
  "(mesa-vulkan-drivers $(dpkg-query -W -f='${Version}' mesa-vulkan-drivers))"
echo "CPU: $(lscpu | sed -n 's/^Model name:\s*//p')"

export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target-wgpu}"
# The tests assert that the adapter wgpu settles on is llvmpipe, and on Vulkan: Mesa's
# OpenGL llvmpipe, wgpu's next choice, names itself llvmpipe too.
export PGS_WGPU_ADAPTER=llvmpipe PGS_WGPU_API=vulkan
start=$(date +%s)
cargo test --release --features wgpu --test wgpu_parity -- --ignored --nocapture --test-threads 1
echo "wgpu parity on lavapipe: passed in $(($(date +%s) - start)) s (build included)"

#!/usr/bin/env bash
# System packages the Python stack needs and pip cannot install:
#   libusb-1.0.so.0 for open3d (Debian package libusb-1.0-0)              — required;
#   chromium + chromium-driver for the real-browser tests of the widgets  — the `browser`
#     tests skip, saying why, where they are missing (Playwright drives Debian's Chromium;
#     it never downloads a browser).
# Installs them with apt-get when run as root; otherwise says exactly what to run.
set -euo pipefail
required=()
optional=()
ldconfig -p 2>/dev/null | grep -q 'libusb-1.0.so.0' || required+=(libusb-1.0-0)
command -v chromium >/dev/null || optional+=(chromium)
command -v chromedriver >/dev/null || optional+=(chromium-driver)
missing=("${required[@]}" "${optional[@]}")
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
  echo "installing system packages: ${missing[*]}"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
elif [ ${#required[@]} -gt 0 ]; then
  echo "litterlab needs the system packages: ${missing[*]}" >&2
  echo "run:  sudo apt-get install -y ${missing[*]}   (Debian/Ubuntu), then re-run make" >&2
  exit 1
else
  echo "note: without ${optional[*]} the browser tests are skipped;" \
    "install with: sudo apt-get install -y ${optional[*]}" >&2
fi

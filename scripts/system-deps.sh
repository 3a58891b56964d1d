#!/usr/bin/env bash
# System libraries the Python stack needs and pip cannot install:
#   libusb-1.0.so.0 for open3d (Debian package libusb-1.0-0).
# Installs them with apt-get when run as root; otherwise says exactly what to run.
set -euo pipefail
missing=()
ldconfig -p 2>/dev/null | grep -q 'libusb-1.0.so.0' || missing+=(libusb-1.0-0)
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
  echo "installing system packages: ${missing[*]}"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
else
  echo "litterlab needs the system packages: ${missing[*]}" >&2
  echo "run:  sudo apt-get install -y ${missing[*]}   (Debian/Ubuntu), then re-run make" >&2
  exit 1
fi

#!/usr/bin/env bash
# Installs the Debian packages tocsim needs, only those that are missing. Safe to run again.
#   --slurm  also the Slurm daemons and munge, for scripts/slurm-local.sh and scripts/test-slurm.sh
#   --fuzz   also clang and its sanitizer runtimes, for scripts/fuzz.sh
#   --format also clang-format, for scripts/check-format.sh
#   --view   also chromium, for the browser tests of `tocsim view` (scripts/test.sh passes it)
# Options may be combined. node and npm (the viewer's build) are installed from Debian when the
# machine has no `node` or `npm` command (a machine with Node.js from elsewhere keeps its own).
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libbullet-dev libbullet-extras-dev liburdfdom-dev libtinyxml-dev libyaml-cpp-dev
  libcli11-dev nlohmann-json3-dev libstb-dev libosmesa6-dev libhdf5-dev libassimp-dev
  googletest libgtest-dev libbenchmark-dev
  ffmpeg gnuplot-nox
  python3-dev python3-numpy python3-pytest python3-h5py pybind11-dev dpkg-dev
)
for option in "$@"; do
  case "$option" in
    --slurm) packages+=(slurm-wlm slurm-client munge) ;;
    --fuzz) packages+=(clang libclang-rt-14-dev) ;;
    --format) packages+=(clang-format-14) ;;
    --view) packages+=(chromium) ;;
    *)
      echo "install-deps.sh: error: unknown option $option (the options are --slurm, --fuzz, --format and --view)" >&2
      exit 2
      ;;
  esac
done
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "tocsim: installing missing Debian packages: ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2

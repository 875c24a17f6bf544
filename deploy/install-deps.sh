#!/usr/bin/env bash
# Installs the Debian 12 packages termes builds against. Idempotent: it asks
# apt only for what is missing, so a warm machine pays nothing.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libboost-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  time
  # The DDS fleet (TERMES_WITH_DDS): Fast DDS 2.9 with its CDR library, the IDL
  # code generator (run at build time; it pulls in a Java runtime) and the
  # `fastdds` command line tool (shm clean, discovery server).
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # DDS Security: deploy/security/make-certs.sh makes the CA, identities and
  # signed permissions with the openssl command.
  openssl
  # termes render and replay: SVG to PNG through librsvg and cairo, a font for
  # the text, and a real browser for the replay page's tests.
  librsvg2-dev fonts-dejavu-core chromium
  # make fuzz: libFuzzer and the sanitizer runtimes come with Debian's clang 14.
  clang libclang-rt-14-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "termes: installing ${missing[*]}" >&2
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

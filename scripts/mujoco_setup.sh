#!/usr/bin/env bash
# Installs the MuJoCo 3.17.0 library for the `mujoco` feature of the quadruped crate and prints the
# variables the build and the run need:
#
#   eval "$(scripts/mujoco_setup.sh)"
#   cargo run --release -p quadruped --features mujoco -- walk --sim mujoco
#
# The library is the self-contained `libmujoco.so.3.17.0` of the `mujoco` 3.17.0 wheel on PyPI
# (`pip download --no-deps`: only the wheel, nothing is installed into Python). It is unpacked into
# `target/mujoco/lib/` of this repository, with the `libmujoco.so` link that the `mujoco-rs` build
# script looks for. The `mujoco-rs` crate ships its FFI bindings, so no libclang is needed.
# Running the script again reuses what it unpacked. Messages go to stderr, the exports to stdout.
set -euo pipefail

VERSION=3.17.0
root="$(cd "$(dirname "$0")/.." && pwd)"
dest="$root/target/mujoco"
lib="$dest/lib"
so="libmujoco.so.$VERSION"

if [ "$(uname -s)" != "Linux" ]; then
    echo "mujoco_setup.sh: only Linux is supported (the wheel's library is a Linux .so)" >&2
    exit 1
fi

if [ ! -f "$lib/$so" ]; then
    py="$(command -v python3 || command -v python || true)"
    if [ -z "$py" ]; then
        echo "mujoco_setup.sh: python3 with pip is needed to download the mujoco wheel" >&2
        exit 1
    fi
    wheels="$dest/wheel"
    mkdir -p "$wheels" "$lib"
    echo "mujoco_setup.sh: downloading the mujoco $VERSION wheel into $wheels" >&2
    "$py" -m pip download --quiet --no-deps --only-binary=:all: --dest "$wheels" "mujoco==$VERSION" >&2
    whl="$(ls "$wheels"/mujoco-"$VERSION"-*.whl | head -n 1)"
    "$py" - "$whl" "$lib" "$so" <<'EOF'
import shutil, sys, zipfile
whl, lib, so = sys.argv[1:]
with zipfile.ZipFile(whl) as z:
    with z.open("mujoco/" + so) as src, open(f"{lib}/{so}", "wb") as dst:
        shutil.copyfileobj(src, dst)
EOF
    rm -rf "$wheels"
    echo "mujoco_setup.sh: unpacked $lib/$so" >&2
fi
ln -sf "$so" "$lib/libmujoco.so"

echo "export MUJOCO_DYNAMIC_LINK_DIR=$lib"
echo "export LD_LIBRARY_PATH=$lib\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"

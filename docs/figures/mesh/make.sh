#!/bin/sh
# Redraw the mesh pictures of docs/user-guide.md ("What the generators build") with
# `delam mesh --png`; run from the repository root after `cargo build --release`:
#     sh docs/figures/mesh/make.sh
# Each picture is written into a scratch folder and copied here (the VTU beside it is not kept).
set -e
B=${DELAM:-target/release/delam}
T=$(mktemp -d)
pic() { # name case width [options...]
    name=$1; case=$2; width=$3; shift 3
    "$B" mesh "$case" --out "$T/$name" --png "$width" "$@" > /dev/null
    cp "$T/$name/mesh.png" "docs/figures/mesh/$name.png"
}
pic bend-a90-rh1 cases/chang-springer/bend-a90-rh1-out.toml 1000 --mark clamped,load
pic bend-a120-rh1 cases/chang-springer/bend-a120-rh1-out.toml 1000 --mark clamped,load
pic grady-beam cases/impact/grady-beam.toml 2400
pic grady-beam-zoom cases/impact/grady-beam.toml 1200 --window 0,-0.5,25,2.5
pic dcb-zoom cases/specimens/dcb.toml 1200 --window 40,-2,62,4 --mark load-upper,load-lower
pic enf-zoom cases/specimens/enf.toml 1200 --window 5,-2,27,4 --mark support-left
pic mmb-zoom cases/specimens/mmb.toml 1200 --window 20,-2,42,4 --mark load-upper
pic gmsh-quarter-bend cases/gmsh/quarter-bend.toml 600
rm -r "$T"

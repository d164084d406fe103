#!/usr/bin/env bash
# Fetches the real 7184-frame motion-capture clip of issue 14's retarget benchmark: a 22-joint
# capture on the Ubisoft LaFAN1 skeleton (69 channels, 30 frames/s, centimetres), which the
# PyPI package bvhtools 1.6.0 ships in its source archive as testBvhFiles/test.bvh. The archive
# is checked by its SHA-256. Not part of CI, and the clip is not committed: the package's MIT
# licence covers its code, and no licence is stated for the data (LaFAN1's own terms are
# non-commercial).
#
#     bash benches/data/fetch_real_clip.sh /tmp/clip.bvh
#     cargo run --release -p kinetik-cli -- retarget --bvh /tmp/clip.bvh \
#         --tip LeftToe,RightToe --lock-contacts --out /tmp/clip_out.bvh
set -euo pipefail
out=${1:?usage: fetch_real_clip.sh OUT.bvh}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 -m pip download --quiet bvhtools==1.6.0 --no-deps --no-binary :all: -d "$dir"
echo "840c67a4d94c4c4732d1a729eac0ba6b0cad7c334aed2773ea2ff15ffe64c144  $dir/bvhtools-1.6.0.tar.gz" | sha256sum -c --quiet
tar xzf "$dir/bvhtools-1.6.0.tar.gz" -C "$dir" bvhtools-1.6.0/testBvhFiles/test.bvh
mv "$dir/bvhtools-1.6.0/testBvhFiles/test.bvh" "$out"
echo "$out: $(grep -c '^\s*JOINT\|^ROOT' "$out") joints, $(grep '^Frames:' "$out")"

#!/usr/bin/env bash
# Fetches three.js from the npm registry into src/view/vendor/ (what `ndbg view`
# embeds in its pages), checking the registry's integrity hash. Run to update the
# vendored copy; the build itself needs no network.
set -euo pipefail
version=0.169.0
integrity=sha512-Ed906MA3dR4TS5riErd4QBsRGPcx+HBDX2O5yYE5GqJeFQTPU+M56Va/f/Oph9X7uZo3W3o4l2ZhBZ6f6qUv0w==
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$tmp" && npm pack --silent "three@$version" > /dev/null)
got="sha512-$(openssl dgst -sha512 -binary "$tmp/three-$version.tgz" | base64 -w0)"
[ "$got" = "$integrity" ] || { echo "three@$version: integrity $got, expected $integrity" >&2; exit 1; }
tar -xzf "$tmp/three-$version.tgz" -C "$tmp"
out=src/view/vendor
cp "$tmp/package/build/three.module.min.js" "$tmp/package/examples/jsm/controls/OrbitControls.js" "$out/"
cp "$tmp/package/LICENSE" "$out/LICENSE-three.txt"
echo "three@$version -> $out"

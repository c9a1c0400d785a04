#!/bin/sh
# The pictures of docs/samples.md (each kind's contact-mode scan) and
# docs/files.md (a tilted scan written as PNG, then levelled), from the
# project's own commands:
#   docs/scripts/sample_images.sh build/bin/telenano
set -e
telenano=$(realpath "${1:-build/bin/telenano}")
images=$(realpath docs/images)
work=$(mktemp -d "${TMPDIR:-/tmp}/telenano-samples.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
sample() { out=$1; shift; "$telenano" sample "$@" -o "$out" --pixels 256 > /dev/null; cp "$out" "$images/$out"; }
# docs/samples.md: every kind with its defaults.
sample sample-particles.png particles
sample sample-particles-cone.png particles --tip-half-angle-deg 20
sample sample-grating.png grating
sample sample-digit.png digit
sample sample-flat.png flat --tilt-deg 1,0.5 --noise-m 0.3e-9
sample sample-qdots.png qdots
sample sample-mica.png mica
# docs/files.md: the tilted digit as PNG, then plane-levelled (with their sidecars).
"$telenano" sample digit -o d.gwy --pixels 256 --tilt-deg 1.5,1 > /dev/null
"$telenano" convert d.gwy files-digit-tilted.png --channel 0 > /dev/null
"$telenano" convert d.gwy files-digit-levelled.png --channel 0 --level plane > /dev/null
cp files-digit-tilted.png files-digit-tilted.png.json files-digit-levelled.png files-digit-levelled.png.json "$images/"

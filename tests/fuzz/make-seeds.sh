#!/bin/sh
# Regenerates the committed seed corpora (corpus/<reader>/) from telenano's own
# writers: tiny virtual samples written as .gwy, .gsf and .txt, plus a few
# hand-made edge cases. Usage: tests/fuzz/make-seeds.sh [path/to/telenano]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$here/../../build/bin/telenano}
out=$here/corpus
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out/gwy" "$out/gsf" "$out/text_matrix" "$out/json" "$out/png" "$out/tiff"

# Small scans of three kinds; the .gwy ones hold two channels (scan + true surface).
"$bin" sample grating -o "$tmp/grating.gwy" --pixels 6,4 >/dev/null
"$bin" sample particles -o "$tmp/particles.gwy" --pixels 5,5 --count 1 --seed 3 >/dev/null
"$bin" sample flat -o "$tmp/flat.gwy" --pixels 3,2 --mode true >/dev/null
for f in grating particles flat; do
  cp "$tmp/$f.gwy" "$out/gwy/$f.gwy"
  "$bin" convert "$tmp/$f.gwy" "$out/gsf/$f.gsf" --channel 0 >/dev/null
  "$bin" convert "$tmp/$f.gwy" "$out/text_matrix/$f.txt" --channel 0 >/dev/null
done
# Units with prefixes and a missing-optional-keys header, as other programs write them.
printf 'Gwyddion Simple Field 1.0\nXRes = 2\nYRes = 1\nXReal = 100\nXYUnits = nm\nZUnits = pA\n\0\0\0\0\0\200?\0\0\0@' \
  > "$out/gsf/prefixed.gsf"
printf '# Channel: Height\n# Width: 80.000 \302\265m\n# Height: 40 \302\265m\n# Value units: nm\n1.5\t2\t-3\t\n4\tnan\t6\t\n' \
  > "$out/text_matrix/gwyddion-export.txt"
# (corpus/gwy/old-gwyo.gwy, the Gwyddion 1 GWYO form, is hand-made and kept as it is.)
# A sidecar and a parameter-like document for the JSON reader.
"$bin" convert "$tmp/flat.gwy" "$tmp/flat.png" --channel 0 >/dev/null
cp "$tmp/flat.png.json" "$out/json/sidecar.json"
# 16-bit grey images as telenano writes them (the image decoders' seeds).
for f in grating particles; do
  "$bin" convert "$tmp/$f.gwy" "$out/png/$f.png" --channel 0 >/dev/null
  "$bin" convert "$tmp/$f.gwy" "$out/tiff/$f.tif" --channel 0 >/dev/null
done
rm -f "$out"/png/*.json "$out"/tiff/*.json
printf '{"a": [1, -2.5e-9, true, null, "\\u00b5m"], "b": {"c": {}}}' > "$out/json/mixed.json"
ls -l "$out"/*

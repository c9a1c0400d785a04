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
mkdir -p "$out/gwy" "$out/gsf" "$out/text_matrix" "$out/json" "$out/png" "$out/tiff" "$out/tnrec"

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
# Height-map images as telenano writes them (16-bit grey PNG and LZW TIFF).
"$bin" convert "$tmp/grating.gwy" "$out/png/grating16.png" --channel 0 >/dev/null
"$bin" convert "$tmp/grating.gwy" "$out/tiff/grating16.tif" --channel 0 >/dev/null
rm -f "$out/png/grating16.png.json" "$out/tiff/grating16.tif.json"
# Layouts other programs write: an 8-bit RGB PNG (a picture), a
# palette PNG, an uncompressed 8-bit grey TIFF and a float32 TIFF.
/usr/bin/python3 - "$out" <<'PY'
import struct, sys, zlib
out = sys.argv[1]
def chunk(kind, data):
    return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data))
def png(path, w, h, depth, colour, rows, interlace=0, extra=b''):
    raw = b''.join(b'\0' + r for r in rows)
    ihdr = struct.pack('>IIBBBBB', w, h, depth, colour, 0, 0, interlace)
    open(path, 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) + extra +
                           chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))
png(out + '/png/rgb8.png', 3, 2, 8, 2, [bytes([255, 0, 0, 0, 255, 0, 0, 0, 255]), bytes([9] * 9)])
png(out + '/png/palette.png', 2, 2, 8, 3, [bytes([0, 1]), bytes([1, 0])],
    extra=chunk(b'PLTE', bytes([0, 0, 0, 200, 100, 50])))
def tiff(path, w, h, bits, fmt, data):
    tags = [(256, 3, 1, w), (257, 3, 1, h), (258, 3, 1, bits), (259, 3, 1, 1), (262, 3, 1, 1),
            (273, 4, 1, 8), (277, 3, 1, 1), (278, 3, 1, h), (279, 4, 1, len(data)), (339, 3, 1, fmt)]
    ifd = struct.pack('<H', len(tags)) + b''.join(struct.pack('<HHII', t, k, n, v) for t, k, n, v in tags) + b'\0' * 4
    open(path, 'wb').write(b'II*\0' + struct.pack('<I', 8 + len(data)) + data + ifd)
tiff(out + '/tiff/grey8.tif', 3, 2, 8, 1, bytes([0, 128, 255, 1, 2, 3]))
tiff(out + '/tiff/float32.tif', 2, 2, 32, 3, struct.pack('<4f', -1.5e-9, 0.0, 2.5e-9, float('nan')))
PY
# Session recordings: a 3-DOF push (samples, axes and particle blocks) and a
# touch, two ticks each, and a push-3d file from before the axes block.
"$bin" teleop --scenario push-3d --duration-s 0.02 --rate-hz 100 --record "$out/tnrec/push3d.tnrec" -o "$tmp/p.csv" >/dev/null
"$bin" teleop --scenario touch-si --duration-s 0.02 --rate-hz 100 --record "$out/tnrec/touch.tnrec" -o "$tmp/t.csv" >/dev/null
cp "$here/../haptics/data/push3d-v1.tnrec" "$out/tnrec/push3d-v1.tnrec"
ls -l "$out"/*

#!/usr/bin/python3
# Re-encode screenshots as 256-colour palette PNGs (the docs' pictures stay
# under 300 KB; the OM camera's noise makes the true-colour ones larger):
#   /usr/bin/python3 docs/scripts/shrink_png.py FILE.png ...
# Needs Pillow (Debian python3-pil, which python3-matplotlib pulls in).
import os
import sys

from PIL import Image

for path in sys.argv[1:]:
    before = os.path.getsize(path)
    img = Image.open(path).convert("RGB")
    img.quantize(colors=256, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE).save(path, optimize=True)
    print(f"{path}: {before} -> {os.path.getsize(path)} bytes")

#!/bin/sh
# The pictures of docs/visulator.md, from the project's own command (offscreen,
# no display needed):
#   docs/scripts/visulator_images.sh build/bin/telenano
set -e
telenano=${1:-build/bin/telenano}
out=docs/images
snap() { "$telenano" snapshot "$@" > /dev/null; }
# The default 3-D view of the particles sample, the tip resting beside the
# largest particle (Fig. 4.6) at the end of its recent path.
snap --sample particles -o $out/visulator-3d.png --width 960 --height 600 --tip-m 7.2e-6,7.75e-6 \
  --trail-m "5.0e-6,9.6e-6;5.5e-6,9.3e-6;6.0e-6,8.9e-6;6.4e-6,8.5e-6;6.8e-6,8.1e-6;7.2e-6,7.75e-6"
# The same with z flattened to 0.4 of Eq. 4.3 and the tip and cantilever meshes.
snap --sample particles -o $out/visulator-3d-mesh.png --width 960 --height 600 --tip-m 3.9e-6,8e-6 \
  --tip-model mesh --alpha-z 0.4 --azimuth-deg 20 --elevation-deg 30
# The etched '3' of Fig. 6.20 with axes and the perceptually uniform map.
snap --sample digit:3 -o $out/visulator-3d-digit-axes.png --width 960 --height 600 --colormap uniform \
  --axes true --azimuth-deg -25 --elevation-deg 50
# InAs quantum dots, 150 nm field (Fig. 4.5).
snap --sample qdots -o $out/visulator-3d-qdots.png --width 960 --height 600 --alpha-z 0.5
# The 2-D view with a line profile, a mouse trace, particle markers and the tip.
snap --sample particles -o $out/visulator-2d.png --view 2d --width 800 --height 600 --tip-m 3.9e-6,8e-6 \
  --profile-m 2.5e-6,8e-6,8.5e-6,8e-6 --trace-m "1e-6,1.5e-6;2e-6,2.2e-6;3e-6,2.0e-6;4.2e-6,3.1e-6;5e-6,4e-6"
# The synthetic OM image: 640x480 at 95 nm/pixel, the tip hidden under the beam.
snap --sample particles -o $out/visulator-om.png --view om --width 480 --height 360 --tip-m 3.9e-6,8e-6 --msaa 0
# The composite layout the app uses.
snap --sample particles -o $out/visulator-composite.png --view composite --width 1024 --height 640 \
  --tip-m 3.9e-6,8e-6 --profile-m 2.5e-6,8e-6,8.5e-6,8e-6

#!/bin/sh
# The pictures of docs/pushing.md Sec. 13 (task-based walk-through), made by
# `telenano assemble --images` on the virtual sample:
#   docs/scripts/pushing_images.sh build/bin/telenano
# Prints each run's JSON summary (the numbers quoted in the docs).
set -e
telenano=$(realpath "${1:-build/bin/telenano}")
images=$(realpath docs/images)
work=$(mktemp -d "${TMPDIR:-/tmp}/telenano-pushing.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
# 1. Four 1 um particles into a line (Fig. 7.24): every picture.
echo '{"line_m": [[8e-6, 20e-6], [22e-6, 20e-6]], "count": 4}' > line.json
"$telenano" assemble --sample particles --targets line.json --images line -o line-result.json
for f in om-start om-detect om-plan om-predictive-1 om-predictive-2 om-predictive-3 om-final \
         calibration push-deflection; do
  cp "line/$f.png" "$images/assembly-${f#om-}.png"
done
# 2. Six particles into an L (a polyline pattern): the plan and the result.
echo '{"polyline_m": [[9e-6, 13e-6], [9e-6, 22e-6], [21e-6, 22e-6]], "count": 6}' > pattern.json
"$telenano" assemble --sample particles --count 6 --targets pattern.json --images pattern -o pattern-result.json
cp pattern/om-plan.png "$images/assembly-pattern-plan.png"
cp pattern/om-final.png "$images/assembly-pattern-final.png"
# 3. Avoidance: particle 1 sits where the tip would land behind particle 0,
#    so the planner pushes 0 in two legs around it.
echo '{"targets_m": [[14e-6, 18e-6]]}' > detour.json
"$telenano" assemble --sample particles --targets detour.json --images detour -o detour-result.json \
  --particles-m "8e-6,20e-6,1e-6;5.5e-6,20.9e-6,1e-6;22e-6,12e-6,1e-6;20e-6,27e-6,1e-6"
cp detour/om-plan.png "$images/assembly-detour-plan.png"
cp detour/om-final.png "$images/assembly-detour-final.png"
ls -l "$images"/assembly-*.png | awk '{print $5, $9}'

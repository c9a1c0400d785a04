#!/bin/sh
# The pictures of docs/haptics.md, from the project's own command:
#   docs/scripts/haptics_images.sh build/bin/telenano
set -e
telenano=${1:-build/bin/telenano}
out=docs/images
log=${TMPDIR:-/tmp}/telenano-haptics-docs.csv
"$telenano" teleop --scenario touch-si -o "$log" --plot $out/haptics-touch-si.png > /dev/null
"$telenano" teleop --scenario touch-si --master-resolution-m 4e-5 -o "$log" --plot $out/haptics-touch-si-encoder.png > /dev/null
"$telenano" teleop --scenario touch-mica -o "$log" --plot $out/haptics-touch-mica.png > /dev/null
"$telenano" teleop --scenario tactile-grating -o "$log" --plot $out/haptics-tactile-grating.png > /dev/null
"$telenano" teleop --scenario tactile-qdots -o "$log" --plot $out/haptics-tactile-qdots.png > /dev/null
rm -f "$log"

#!/bin/sh
# The screenshots of docs/user-guide.md, made by the app itself under Xvfb
# with the scripts of docs/scripts/gui/ (telenano gui --script):
#   docs/scripts/user_guide_images.sh build/bin/telenano
set -e
telenano=$(realpath "${1:-build/bin/telenano}")
scripts=$(realpath docs/scripts/gui)
shrink=$(realpath docs/scripts/shrink_png.py)
images=$(realpath docs/images)
work=$(mktemp -d "${TMPDIR:-/tmp}/telenano-guide.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
mkdir -p shots
"$telenano" demo --out-dir out > /dev/null 2>&1
# The watchdog at 100 periods: on a shared build machine a few-ms preemption
# would latch it (as it should on a rig) and put a fault banner in the pictures.
gui() { xvfb-run -a -s "-screen 0 1600x1000x24" "$telenano" gui --width 1280 --height 800 --out-dir out \
          --watchdog-periods 100 "$@" > /dev/null; }
gui --script "$scripts/touch.txt"
gui --replay shots/touch.tnrec --replay-speed 2 --script "$scripts/replay.txt"
gui --script "$scripts/tactile.txt"
gui --script "$scripts/viewer.txt"
gui --script "$scripts/params.txt"
gui --script "$scripts/push.txt"
gui --script "$scripts/training.txt"
gui --slave comedi:sim --script "$scripts/slave-comedi.txt"
# An observer: a slave-serve on loopback (one session), a teleop master on it, the app watching.
"$telenano" slave-serve --listen 127.0.0.1:0 --sessions 1 > serve.out &
sleep 2
port=$(sed -n 's/.*"tcp_port": \([0-9]*\).*/\1/p' serve.out | head -1)
"$telenano" teleop --scenario touch-si --duration-s 8 --slave "net://127.0.0.1:$port" -o shots/observed.csv > /dev/null &
gui --observe "127.0.0.1:$port" --script "$scripts/observe.txt"
wait
gui --script "$scripts/push3d.txt"
# The wizard's panel needs the full height: 1600x1000.
gui --width 1600 --height 1000 --slave comedi:sim --rig-set deflection_sensitivity_m_per_V=40e-9 --mode calibration \
    --script "$scripts/calibration.txt"
# The OM camera's noise makes these large: 256-colour palettes.
/usr/bin/python3 "$shrink" shots/guide-push-*.png
for f in shots/*.png; do cp "$f" "$images/"; done
# The replay example of the guide's "Recording and replay".
"$telenano" replay shots/touch.tnrec -o shots/touch.csv
head -2 shots/touch.csv
ls -l shots/*.png | awk '{print $5, $9}'

#!/bin/sh
# The pictures of docs/training.md: a demo trainee's record (novice attempts
# first, then expert ones, as a trainee improving), its report, and the
# learning curves the report embeds, extracted as PNG files.
#   sh docs/scripts/training_images.sh build/bin/telenano
set -e
TN=${1:-build/bin/telenano}
OUT=docs/images
WORK=$(mktemp -d)
DB=$WORK/demo.sqlite
run() { "$TN" train run "$@" --trainee demo --db "$DB" > /dev/null; }
for s in 1 2; do run touch --operator builtin:novice --seed $s; done
for s in 1 2 3 4 5; do run touch --seed $s; done
run approach --operator builtin:novice --seed 1
for s in 1 2 3 4; do run approach --seed $s; done
run push --operator builtin:novice --seed 1
for s in 1 2 3; do run push --seed $s; done
"$TN" train run touch --operator builtin:novice --seed 3 --db "$DB" -o "$WORK/novice-touch.csv" > /dev/null
"$TN" train report --trainee demo --db "$DB" -o "$WORK/report.html" --csv "$WORK/attempts.csv" > /dev/null
# The embedded learning curves, as files.
python3 - "$WORK/report.html" "$OUT" <<'PY'
import base64, re, sys
html = open(sys.argv[1]).read()
for name, data in re.findall(r'alt="learning curve: (\w+)" src="data:image/png;base64,([^"]+)"', html):
    open(f"{sys.argv[2]}/training-curve-{name}.png", "wb").write(base64.b64decode(data))
PY
cp "$WORK/report.html" "$OUT/training-report-demo.html"
cp "$WORK/novice-touch.csv" "$WORK/attempts.csv" /tmp/ 2>/dev/null || true
rm -rf "$WORK"

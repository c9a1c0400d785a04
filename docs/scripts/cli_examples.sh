#!/bin/sh
# cli_examples.sh - run every `telenano ...` command documented in README.md
# and docs/*.md and record what it printed and wrote, so that two builds (say,
# before and after a refactor) can be shown to give byte-identical CLI output.
#
#   sh docs/scripts/cli_examples.sh TELENANO_BINARY OUT_DIR
#   sh docs/scripts/cli_examples.sh --compare DIR_A DIR_B
#
# Run mode: OUT_DIR must not exist or be empty. Per command N (001, 002, ...)
#   OUT_DIR/N.cmd    the shell line run (setup lines from the docs, then the command)
#   OUT_DIR/N.out    stdout, masked (see MASKS); N.out.raw is kept when masking changed it
#   OUT_DIR/N.err    stderr, masked; N.err.raw likewise
#   OUT_DIR/N.rc     exit code (124: killed by the timeout)
#   OUT_DIR/N.files  "sha256  path" of every file the command created or rewrote
#                    in its working directory OUT_DIR/work-N (text files masked
#                    before hashing are marked "(masked)")
# plus F01..F06 for the fixtures below, index.tsv (N, doc locations, command),
# skipped.tsv (reason, doc location, command), times.tsv and summary.txt
# (timings; not compared) and mask.sed (the masks applied, for the record).
# Compare mode: commands are matched by the text of their .cmd, so renumbering
# does not matter; prints each command whose stdout, stderr, rc or files
# differ, and those found on one side only; exit 1 if anything differs.
#
# Extraction (the python3 block below, Debian's /usr/bin/python3): fenced
# blocks tagged sh/bash/shell/console/text or untagged (in a block with `$ `
# prompts only the prompt lines count), with `\` continuations joined and
# trailing `# comments` dropped, plus inline `telenano ...` spans in prose and
# tables. `echo|printf|head ... > FILE` lines before a command in the same
# block (or before `;` on its line) are kept as its setup. Lines such as
# `telenano forces: my.json: ...` are quoted error messages, not commands.
# `telenano <command> --help` is expanded over every subcommand the docs use.
# A synopsis whose placeholders are all in [optional] parts runs with those
# parts dropped (`telenano tribology push.csv [--preset P]` -> `telenano
# tribology push.csv`). Duplicates run once (index.tsv lists every place). Inline mentions with
# options only (`telenano convert --level plane`) are run as well: cheap, and
# their usage errors are CLI output too.
#
# Skipped (with the reason in skipped.tsv):
#   - synopses: `...`, `[optional]`, `a|b`, `<x>` or FILE/IN/OUT/KIND/NAME/DIR
#     placeholders - not runnable as written (found automatically);
#   - `telenano` alone and `telenano gui ...`: open the desktop window (display);
#   - `telenano bench ...` (not `bench --help`): prints timing figures only,
#     nothing reproducible to compare, and `bench realtime` alone runs 60 s on
#     the wall clock (`make bench` covers them);
#   - anything with `--realtime`: the loop thread on the wall clock;
#   - `telenano rig-sim ...` (a server until a signal) and anything naming a
#     `nanonis://` controller (docs/rig.md).
#
# Layout: each command runs in OUT_DIR/work-N with `telenano` on PATH
# (OUT_DIR/bin/telenano -> TELENANO_BINARY), stdin /dev/null, a timeout of
# CLI_EXAMPLES_TIMEOUT seconds (default 120), LC_ALL=C, TZ=UTC, no DISPLAY /
# WAYLAND_DISPLAY, HOME=OUT_DIR/home, TMPDIR=OUT_DIR/tmp and the TELENANO_*
# variables unset (the binary's compiled-in asset paths are what is tested).
# `../shared/samples/...` resolves to OUT_DIR/shared/samples, a copy of the
# repo's ../shared/samples (top-level files); an argument naming a sample
# (`chip.gwy`) or a fixture (with its `.json` sidecar) gets a fresh copy in the
# work directory; `assets/...` gets a symlink to the repo's assets.
# Fixtures for files the docs take as given, made first by the binary under
# test and recorded like the commands (F01..F06):
#   scan.gwy  telenano sample particles -o scan.gwy --pixels 128
#   scan.png  telenano convert scan.gwy scan.png      (+ scan.png.json)
#   scan.tif  telenano convert scan.gwy scan.tif      (+ scan.tif.json)
#   plain.png telenano convert scan.gwy plain.png, sidecar removed
#   d.gwy     telenano sample digit -o d.gwy --pixels 256 --tilt-deg 1.5,1
#   push.csv  telenano push --preset thesis-7.5.4 --distance-m 0.4e-6 -o push.csv
#   my.json   a parameter file with the misspelt key of docs/physics.md
# (out/session-*.tnrec of `telenano replay` needs the desktop app: not made.)
#
# MASKS (applied by sed to stdout, stderr and, before hashing, to written
# .json/.csv/.txt files; each hides a run-dependent value only; the sed script
# is OUT_DIR/mask.sed):
#   M1 paths: OUT_DIR/work-N -> <WORK>, OUT_DIR -> <OUT>, TELENANO_BINARY ->
#      <BIN>, the binary's source tree (dirname BIN/../.. when it holds
#      CMakeLists.txt: asset and shader paths are compiled in) -> <SRC>, the
#      docs' repo -> <REPO>; none of them shows up in today's outputs, they
#      guard error messages;
#   M2 wall-clock figures, by JSON key: "ms", "setup_ms", "draw_ms" (snapshot,
#      demo), "wall_s" (push, assemble's result.json), "speed_vs_real_time"
#      (push), "median_compute_s" (teleop: the simulated clock makes every
#      other loop figure reproducible) -> "<masked>"; the only mask that fires;
#   M3 Gwyddion's private temp folders telenano-gwy-XXXXXX -> telenano-gwy-<tmp>
#      (a guard, like M1).
#
# Environment: CLI_EXAMPLES_REPO (the docs to read; default this script's
# repo), CLI_EXAMPLES_TIMEOUT (seconds per command, default 120).

set -u
PY=/usr/bin/python3
LC_ALL=C; export LC_ALL   # byte order for sort/join, and for the commands

usage() {
  echo "usage: sh $0 TELENANO_BINARY OUT_DIR" >&2
  echo "       sh $0 --compare DIR_A DIR_B" >&2
  exit 2
}

# ---------------------------------------------------------------- compare mode
# Pair records by the sha256 of their .cmd text, then compare the four parts.
records() {  # records DIR: "KIND-SHA256(cmd) ID" for every DIR/ID.cmd, sorted
  for f in "$1"/*.cmd; do
    [ -e "$f" ] || continue
    id=$(basename "$f" .cmd)
    # Fixtures get their own keys: F02 runs the same line as a doc command.
    case $id in F*) kind=fixture ;; *) kind=doc ;; esac
    printf '%s-%s %s\n' "$kind" "$(sha256sum < "$f" | cut -c1-64)" "$id"
  done | sort
}
compare() {
  A=$1 B=$2
  if [ ! -d "$A" ] || [ ! -d "$B" ]; then echo "--compare: $A and $B must be directories" >&2; exit 2; fi
  tmp=$(mktemp -d) || exit 2
  records "$A" > "$tmp/A"
  records "$B" > "$tmp/B"
  if [ ! -s "$tmp/A" ] || [ ! -s "$tmp/B" ]; then
    echo "--compare: no records (*.cmd) in $A or $B" >&2; rm -rf "$tmp"; exit 2
  fi
  join -a1 -a2 -e - -o 0,1.2,2.2 "$tmp/A" "$tmp/B" | sort -k2,2 -k3,3 > "$tmp/pairs"
  ndiff=0 nsame=0
  while read -r _key ia ib; do
    if [ "$ib" = - ]; then
      printf 'only in %s: %s: %s\n' "$A" "$ia" "$(cat "$A/$ia.cmd")"; ndiff=$((ndiff + 1)); continue
    fi
    if [ "$ia" = - ]; then
      printf 'only in %s: %s: %s\n' "$B" "$ib" "$(cat "$B/$ib.cmd")"; ndiff=$((ndiff + 1)); continue
    fi
    parts=""
    for p in out err rc files; do
      cmp -s "$A/$ia.$p" "$B/$ib.$p" || parts="$parts $p"
    done
    if [ -n "$parts" ]; then
      ndiff=$((ndiff + 1))
      printf 'DIFFERS (%s / %s):%s: %s\n' "$ia" "$ib" "$parts" "$(cat "$A/$ia.cmd")"
      for p in $parts; do
        diff -u "$A/$ia.$p" "$B/$ib.$p" | sed -n '3,14s/^/    /p'
      done
    else
      nsame=$((nsame + 1))
    fi
  done < "$tmp/pairs"
  rm -rf "$tmp"
  echo "compare: $nsame identical, $ndiff differing or unmatched"
  [ "$ndiff" -eq 0 ]
}

if [ "${1:-}" = "--compare" ]; then
  [ $# -eq 3 ] || usage
  compare "$2" "$3"
  exit $?
fi
[ $# -eq 2 ] || usage

# ---------------------------------------------------------------- setup
BIN=$(cd "$(dirname "$1")" 2>/dev/null && pwd)/$(basename "$1")
if [ ! -f "$BIN" ] || [ ! -x "$BIN" ]; then echo "not an executable: $1" >&2; exit 2; fi
mkdir -p "$2" || exit 2
OUT=$(cd "$2" && pwd)
[ -z "$(ls -A "$OUT")" ] || { echo "$OUT is not empty; give a new directory" >&2; exit 2; }
REPO=${CLI_EXAMPLES_REPO:-$(cd "$(dirname "$0")/../.." && pwd)}
REPO=$(cd "$REPO" && pwd) || exit 2
TIMEOUT_S=${CLI_EXAMPLES_TIMEOUT:-120}
SRC=$(cd "$(dirname "$BIN")/../.." && pwd)
[ -f "$SRC/CMakeLists.txt" ] || SRC=""
T_START=$(date +%s)

mkdir -p "$OUT/bin" "$OUT/home" "$OUT/tmp" "$OUT/fixtures" "$OUT/shared/samples"
ln -s "$BIN" "$OUT/bin/telenano"
# Copies (not links), so that no command can write into the real samples.
for f in "$REPO/../shared/samples"/*; do
  [ -f "$f" ] && cp "$f" "$OUT/shared/samples/" && cp "$f" "$OUT/fixtures/"
done
printf '%s\n' '{"preset": "my", "source": "docs/physics.md, the validation example", "values": {"tip_radus_m": 3e-08}}' > "$OUT/fixtures/my.json"

# The masks (see MASKS above), as one sed script; paths longest first.
sed_escape() { printf '%s\n' "$1" | sed 's/[][\.*^$/&|+?(){}]/\\&/g'; }
{
  for pair in "<OUT>=$OUT" "<BIN>=$BIN" "<SRC>=$SRC" "<REPO>=$REPO"; do
    name=${pair%%=*} path=${pair#*=}
    [ -n "$path" ] && printf '%s\t%s\n' "${#path}" "s|$(sed_escape "$path")|$name|g"
  done | sort -rn | cut -f2
  printf '%s\n' 's|<OUT>/work-[A-Z0-9]+|<WORK>|g'
  printf '%s\n' 's/("(ms|setup_ms|draw_ms|wall_s|speed_vs_real_time|median_compute_s)": *)(-?[0-9][0-9.eE+-]*|null)/\1"<masked>"/g'
  printf '%s\n' 's/telenano-gwy-[A-Za-z0-9]{6}/telenano-gwy-<tmp>/g'
} > "$OUT/mask.sed"

# mask FILE_IN FILE_OUT: apply the masks; keep FILE_IN only when they changed it.
mask() {
  sed -E -f "$OUT/mask.sed" "$1" > "$2"
  if cmp -s "$1" "$2"; then rm -f "$1"; fi
}

# run_one ID: run OUT_DIR/ID.cmd in OUT_DIR/work-ID and record the results.
run_one() {
  id=$1
  w="$OUT/work-$id"
  mkdir -p "$w"
  line=$(cat "$OUT/$id.cmd")
  # Fresh copies of the samples and fixtures the command names, with sidecars.
  set -f
  for tok in $(printf '%s\n' "$line" | tr -s " \t;'\"=,<>|" '\n'); do
    for cand in "$tok" "$tok.json"; do
      case $cand in */*|.*) continue ;; esac
      if [ -f "$OUT/fixtures/$cand" ]; then cp "$OUT/fixtures/$cand" "$w/$cand"; fi
    done
  done
  set +f
  case $line in *assets/*) ln -s "$REPO/assets" "$w/assets" ;; esac
  # Anything older than the marker was put there by us.
  find "$w" -type f -exec touch -h -t 200001010000 {} +
  touch -t 200001010001 "$OUT/.marker-$id"
  t0=$(date +%s.%N)
  (cd "$w" && env -u DISPLAY -u WAYLAND_DISPLAY -u TELENANO_ASSETS_DIR \
      -u TELENANO_SHADERS_DIR -u TELENANO_GWYDDION \
      PATH="$OUT/bin:$PATH" LC_ALL=C TZ=UTC HOME="$OUT/home" TMPDIR="$OUT/tmp" \
      timeout -k 10 "$TIMEOUT_S" sh -c "$line" \
      < /dev/null > "$OUT/$id.out.raw" 2> "$OUT/$id.err.raw")
  echo $? > "$OUT/$id.rc"
  t1=$(date +%s.%N)
  printf '%s\t%s\t%s\n' "$id" "$(echo "$t1 - $t0" | awk '{printf "%.2f", $1 - $3}')" "$line" >> "$OUT/times.tsv"
  mask "$OUT/$id.out.raw" "$OUT/$id.out"
  mask "$OUT/$id.err.raw" "$OUT/$id.err"
  # Hash every file the command created or rewrote (text ones masked first).
  (cd "$w" && find . -type f -newer "$OUT/.marker-$id" | sed 's|^\./||' | LC_ALL=C sort) |
  while IFS= read -r f; do
    case $f in
      *.json|*.csv|*.txt)
        masked=$(sed -E -f "$OUT/mask.sed" "$w/$f" | sha256sum | cut -c1-64)
        raw=$(sha256sum < "$w/$f" | cut -c1-64)
        if [ "$masked" = "$raw" ]; then printf '%s  %s\n' "$raw" "$f"
        else printf '%s  %s (masked)\n' "$masked" "$f"; fi ;;
      *) printf '%s  %s\n' "$(sha256sum < "$w/$f" | cut -c1-64)" "$f" ;;
    esac
  done > "$OUT/$id.files"
  rm -f "$OUT/.marker-$id"
}

# ---------------------------------------------------------------- fixtures
# F01..F06: input files the docs assume; made by the binary under test.
fixture() {  # fixture ID 'COMMAND' FILE...: run COMMAND, keep FILE... as fixtures
  id=$1 line=$2; shift 2
  printf '%s\n' "$line" > "$OUT/$id.cmd"
  run_one "$id"
  for f in "$@"; do cp "$OUT/work-$id/$f" "$OUT/fixtures/$f" || echo "fixture $f missing" >&2; done
}
fixture F01 'telenano sample particles -o scan.gwy --pixels 128' scan.gwy
fixture F02 'telenano convert scan.gwy scan.png' scan.png scan.png.json
fixture F03 'telenano convert scan.gwy scan.tif' scan.tif scan.tif.json
fixture F04 'telenano convert scan.gwy plain.png; rm plain.png.json' plain.png
fixture F05 'telenano sample digit -o d.gwy --pixels 256 --tilt-deg 1.5,1' d.gwy
fixture F06 'telenano push --preset thesis-7.5.4 --distance-m 0.4e-6 -o push.csv' push.csv

# ---------------------------------------------------------------- extraction
# Writes N.cmd for each runnable command, index.tsv and skipped.tsv.
"$PY" - "$REPO" "$OUT" <<'PYEOF' || { echo "extraction failed" >&2; exit 1; }
import os, re, sys
repo, out = sys.argv[1], sys.argv[2]
docs = ['README.md'] + sorted('docs/' + f for f in os.listdir(os.path.join(repo, 'docs')) if f.endswith('.md'))
IS_CMD = re.compile(r'^telenano(\s|$)')
IS_SETUP = re.compile(r'^(echo|printf|head)\s.*>\s*\S+$')
PLACEHOLDER = re.compile(r'\.\.\.|…|\[|\]|<[a-z-]+>|(^|\s)[^\s\'"]*\|[^\s\'"]*|\b(FILE|IN|OUT|KIND|NAME|DIR)\b')
found = []  # (where, setup lines, command)

def add(where, setup, cmd):
    cmd = re.sub(r'\s+#(\s.*)?$', '', cmd)
    cmd = ' '.join(cmd.split())
    words = cmd.split(' ')
    if len(words) > 1 and words[1].endswith(':'):
        return  # a quoted message such as "telenano info: FILE: ..."
    found.append((where, list(setup), cmd))

for doc in docs:
    lines = open(os.path.join(repo, doc), encoding='utf-8').read().split('\n')
    para, para_line, n = [], 0, 0
    def flush():
        for m in re.finditer(r'`([^`]+)`', ' '.join(para)):
            s = m.group(1).replace('\\|', '|').strip()
            if IS_CMD.match(s):
                add('%s:%d' % (doc, para_line), [], s)
    while n < len(lines):
        line = lines[n]; n += 1
        fence = re.match(r'^\s*(```+|~~~+)\s*([^\s`]*)', line)
        if fence:                                   # a fenced block
            flush(); para = []
            body = []
            while n < len(lines) and not lines[n].strip().startswith(fence.group(1)):
                body.append((n + 1, lines[n])); n += 1
            n += 1
            if fence.group(2).lower() not in ('', 'sh', 'bash', 'shell', 'console', 'text'):
                continue
            prompt = any(l.lstrip().startswith('$ ') for _, l in body)
            setup, k = [], 0
            while k < len(body):
                where, l = body[k]; k += 1
                while l.rstrip().endswith('\\') and k < len(body):
                    l = l.rstrip()[:-1] + ' ' + body[k][1].strip(); k += 1
                l = l.strip()
                if prompt:
                    if not l.startswith('$ '):
                        continue                    # printed output
                    l = l[2:].strip()
                parts = [p.strip() for p in re.split(r'\s*(?:;|&&)\s+', l) if p.strip()]
                for i, p in enumerate(parts):
                    if IS_CMD.match(p):
                        add('%s:%d' % (doc, where), setup + [q for q in parts[:i] if IS_SETUP.match(q)], p)
                    elif IS_SETUP.match(p) and len(parts) == 1:
                        setup.append(p)
            continue
        if line.strip():
            if not para: para_line = n
            para.append(line.strip())
        else:
            flush(); para = []
    flush()

# telenano <command> --help for every subcommand the docs use (not gui).
subs = sorted({c.split(' ')[1] for _, _, c in found
               if len(c.split(' ')) > 1 and re.match(r'^[a-z][a-z-]*$', c.split(' ')[1]) and c.split(' ')[1] != 'gui'})
expanded = []
for where, setup, cmd in found:
    if '<command>' in cmd:
        expanded += [(where, setup, cmd.replace('<command>', s)) for s in subs]
    else:
        expanded.append((where, setup, cmd))

# The explicit skip list: (pattern, reason); synopses are found by PLACEHOLDER.
SKIP = [
    (r'^telenano$|^telenano gui( |$)', 'opens the desktop window (needs a display)'),
    (r'^telenano bench( |$)(?!--help$)', 'benchmark: timing figures only; bench realtime alone runs 60 s on the wall clock'),
    (r' --realtime( |$)', 'loop thread on the wall clock'),
    (r'^telenano rig-sim( |$)(?!--help$)', 'a server: it runs until SIGINT or SIGTERM'),
    (r'nanonis://', 'needs a Nanonis controller or a running telenano rig-sim'),
]
def skip_reason(cmd):
    for pattern, reason in SKIP:
        if re.search(pattern, cmd):
            return reason
    if PLACEHOLDER.search(cmd):
        return 'synopsis with placeholders, not runnable as written'
    return None

# A synopsis whose placeholders are all inside [optional] parts runs without them.
def required_part(cmd):
    reduced = cmd
    while re.search(r'\s*\[[^][]*\]', reduced):
        reduced = re.sub(r'\s*\[[^][]*\]', '', reduced)
    return reduced if reduced != cmd and skip_reason(reduced) is None else None

runs, places, skipped = [], {}, []
for where, setup, cmd in expanded:
    if skip_reason(cmd) and required_part(cmd):
        cmd, where = required_part(cmd), where + '(synopsis)'
    line = '; '.join(setup + [cmd])
    reason = skip_reason(cmd)
    if reason:
        skipped.append((reason, where, line)); continue
    if line not in places:
        places[line] = []; runs.append(line)
    places[line].append(where)
with open(os.path.join(out, 'index.tsv'), 'w', encoding='utf-8') as idx:
    for i, line in enumerate(runs, 1):
        open(os.path.join(out, '%03d.cmd' % i), 'w', encoding='utf-8').write(line + '\n')
        idx.write('%03d\t%s\t%s\n' % (i, ' '.join(places[line]), line))
with open(os.path.join(out, 'skipped.tsv'), 'w', encoding='utf-8') as sk:
    for r in skipped:
        sk.write('%s\t%s\t%s\n' % r)
msg = ('extracted %d command lines (%d after expanding <command> --help), %d distinct to run, %d skipped'
       % (len(found), len(expanded), len(runs), len(skipped)))
open(os.path.join(out, 'extract.txt'), 'w', encoding='utf-8').write(msg + '\n')
print(msg)
PYEOF

# ---------------------------------------------------------------- run
for c in "$OUT"/[0-9][0-9][0-9].cmd; do
  [ -e "$c" ] || continue
  id=$(basename "$c" .cmd)
  run_one "$id"
  printf '%s rc=%s %s\n' "$id" "$(cat "$OUT/$id.rc")" "$(cat "$c")"
done

# ---------------------------------------------------------------- summary
T_END=$(date +%s)
{
  cat "$OUT/extract.txt"
  echo "binary: $BIN"
  echo "docs: $REPO"
  echo "commands run: $(wc -l < "$OUT/index.tsv") (+ $(cat "$OUT"/F*.cmd | wc -l) fixtures)"
  echo "skipped: $(wc -l < "$OUT/skipped.tsv")"
  echo "nonzero exit codes: $(cat "$OUT"/*.rc | grep -vc '^0$')"
  echo "timeouts: $(cat "$OUT"/*.rc | grep -c '^124$')"
  echo "total time: $((T_END - T_START)) s"
} | tee "$OUT/summary.txt"

#!/bin/sh
# The component graph of docs/architecture.md, drawn from the dependency rule
# itself: build/components.txt, which the top-level CMakeLists.txt writes from
# its telenano_component() table at configure time (one line a component,
# "name|folder,folder|used,used"). An arrow A -> B: A may include and link B
# and, through it, what B uses; arrows implied by others are left out (tred,
# the transitive reduction), so that the picture shows the layers. Needs
# Graphviz (Debian package graphviz).
#   sh docs/scripts/architecture_diagram.sh [build/components.txt] [docs/images/architecture.png]
set -e
rules=${1:-build/components.txt}
out=${2:-docs/images/architecture.png}
[ -r "$rules" ] || { echo "architecture_diagram.sh: no $rules (configure the build first)" >&2; exit 2; }
command -v dot >/dev/null || { echo "architecture_diagram.sh: no Graphviz dot (apt-get install graphviz)" >&2; exit 2; }
dot_file=$(mktemp "${TMPDIR:-/tmp}/telenano-architecture.XXXXXX")
trap 'rm -f "$dot_file"' EXIT
awk -F'|' '
  # The module (top-level folder) of a component: its first folder'"'"'s first part.
  function module(dirs) { split(dirs, d, ","); split(d[1], p, "/"); return p[1] }
  # Its folders: one alone in full, several as the module and their names, five a line.
  function folders(dirs,    d, n, i, s, p) {
    n = split(dirs, d, ",")
    if (n == 1) return d[1] "/"
    split(d[1], p, "/")
    s = p[1] "/{"
    for (i = 1; i <= n; ++i) { split(d[i], p, "/"); s = s (i > 1 ? (i % 5 == 1 ? ",\\n" : ", ") : "") p[2] }
    return s "}"
  }
  {
    name[NR] = $1; dirs[NR] = $2; uses[NR] = $3; mod[NR] = module($2); count = NR
    if (!(mod[NR] in seen)) { seen[mod[NR]] = 1; order[++mods] = mod[NR] }
  }
  END {
    print "digraph telenano {"
    print "  graph [rankdir=BT, fontname=\"DejaVu Sans\", fontsize=13, nodesep=0.35, ranksep=0.55, pad=0.2];"
    print "  node [shape=box, style=\"rounded,filled\", fontname=\"DejaVu Sans\", fontsize=11, margin=\"0.15,0.06\"];"
    print "  edge [color=\"#55606e\", arrowsize=0.7];"
    fill["physics"] = "#e3efe0"; fill["render"] = "#e6e9f5"; fill["haptics"] = "#f7e7dc"; fill["app"] = "#f3f0d9"
    for (m = 1; m <= mods; ++m) {
      printf "  subgraph cluster_%s {\n    label=\"%s/\"; style=rounded; color=\"#9aa3ad\"; fontcolor=\"#3a434d\";\n", order[m], order[m]
      for (i = 1; i <= count; ++i)
        if (mod[i] == order[m])
          printf "    \"%s\" [label=\"%s\\n%s\", fillcolor=\"%s\"];\n", name[i], name[i], folders(dirs[i]), fill[order[m]]
      print "  }"
    }
    for (i = 1; i <= count; ++i) {
      n = split(uses[i], u, ",")
      for (j = 1; j <= n; ++j) if (u[j] != "") printf "  \"%s\" -> \"%s\";\n", name[i], u[j]
    }
    print "}"
  }' "$rules" > "$dot_file"
tred "$dot_file" | dot -Tpng -Gdpi=110 -o "$out"
echo "$out"

#!/bin/sh
# circles.sh [--edges] OBJ... -- call circles between object files.
#
# A -> B when A uses a symbol B defines (nm); a circle is a set of objects
# that reach each other (A -> B -> ... -> A).  The house's floors have calls
# going one way only (docs/ARCHITECTURE.md), so there should be none: prints
# each circle with the symbols behind its edges and exits 1, or prints
# "no call circle between N objects" and exits 0.  `make circles` runs it on
# the library's objects.  --edges prints the calls instead, one line
# "A B SYMBOL" per symbol A uses from B (tests/test_layers.c checks the
# floors with it).
set -u
edges_only=0
[ "${1:-}" = "--edges" ] && { edges_only=1; shift; }
[ $# -gt 0 ] || { echo "usage: tools/circles.sh [--edges] OBJ..." >&2; exit 2; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/circles.XXXXXX") || exit 2
trap 'rm -rf "$tmp"' EXIT
nm -A --defined-only "$@" 2>/dev/null | awk '$2 ~ /^[TDBRCVGS]$/ { sub(/:.*/, "", $1); print $3, $1 }' >"$tmp/defs"
nm -A --undefined-only "$@" 2>/dev/null | awk '{ sub(/:.*/, "", $1); print $NF, $1 }' >"$tmp/uses"
# edges "A B symbol", once per (A, B, symbol)
awk 'NR == FNR { def[$1] = $2; next } ($1 in def) && def[$1] != $2 { print $2, def[$1], $1 }' "$tmp/defs" "$tmp/uses" |
    sort -u >"$tmp/edges"
[ "$edges_only" = 1 ] && { cat "$tmp/edges"; exit 0; }
awk '{ print $1, $2 }' "$tmp/edges" | sort -u >"$tmp/pairs"
# tsort names one loop at a time: report it, drop its edges, look again
found=0
while :; do
    loop=$(tsort "$tmp/pairs" 2>&1 >/dev/null |
        awk '/input contains a loop/ { n++; next } n == 1 { sub(/^tsort: /, ""); print }')
    [ -n "$loop" ] || break
    found=$((found + 1))
    echo "call circle $found:"
    printf '%s\n' "$loop" >"$tmp/loop"
    # the edges among the loop's members, with their symbols
    awk 'NR == FNR { in_loop[$1] = 1; next } ($1 in in_loop) && ($2 in in_loop) { e = $1 " -> " $2; s[e] = s[e] " " $3 }
         END { for (e in s) print "  " e ":" s[e] }' "$tmp/loop" "$tmp/edges" | sort
    awk 'NR == FNR { in_loop[$1] = 1; next } !(($1 in in_loop) && ($2 in in_loop))' "$tmp/loop" "$tmp/pairs" >"$tmp/rest"
    mv "$tmp/rest" "$tmp/pairs"
done
if [ "$found" -gt 0 ]; then
    echo "$found call circle(s) between object files"
    exit 1
fi
echo "no call circle between $# objects"

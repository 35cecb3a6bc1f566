#!/bin/sh
# The layering check of make check (docs/layering.md). The modules are the
# folders of src/, in this order from the bottom:
#   util ; deck ; model ; elem, loads ; solve ; output, study ; cli
# A module may use the ones below it, loads may use elem, and solve and loads
# do not read the deck. The graph is what the code really does:
#   - a symbol that an object of build/obj/A/ leaves undefined (nm -u) and an
#     object of build/obj/B/ defines is an edge A -> B;
#   - a direct #include "..." of a file of A (src/A/*.[ch], and for the public
#     header include/rflex/A.h) naming B's header is an edge A -> B
#     ("rflex/B.h", "../B/x.h"; "rflex/diag.h" is util's).
# It prints the graph, with every reference of an edge against the rules, and
# fails on such an edge that tests/layering.allow does not list, and on a
# listed edge that is gone or that the rules allow: the list can only shrink.
# (src/cli is linked into build/rflex, not build/obj: its edges are its
# includes; it may use every module.)
#   sh tests/layering.sh        (needs build/obj: make build/librflex.a)
set -eu
cd "$(dirname "$0")/.."
allow=tests/layering.allow
if ! ls build/obj/*/*.o >/dev/null 2>&1; then
    echo "layering: no objects in build/obj: make build/librflex.a first" >&2
    exit 2
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM

# symbols: "D module symbol object" for each definition, "U ..." for each use
for o in build/obj/*/*.o; do
    m=${o#build/obj/}
    m=${m%%/*}
    b=$(basename "$o" .o)
    [ -f "src/$m/$b.c" ] || continue # a stale object: its source is gone
    nm -g --defined-only "$o" | awk -v m="$m" -v o="$m/$b.o" 'NF >= 3 { print "D", m, $3, o }'
    nm -u "$o" | awk -v m="$m" -v o="$m/$b.o" 'NF >= 2 { print "U", m, $NF, o }'
done >"$tmp/syms"

# includes: "I module target-module file header"
for f in src/*/*.c src/*/*.h include/rflex/*.h; do
    [ -f "$f" ] || continue
    case $f in
    include/rflex/*) m=$(basename "$f" .h) ;;
    *)
        m=${f#src/}
        m=${m%%/*}
        ;;
    esac
    [ "$m" = diag ] && m=util
    awk -v m="$m" -v f="$f" '
        /^[ \t]*#[ \t]*include[ \t]*"/ {
            p = $0
            sub(/^[^"]*"/, "", p)
            sub(/".*/, "", p)
            t = ""
            if (p ~ /^rflex\//) { t = p; sub(/^rflex\//, "", t); sub(/\.h$/, "", t) }
            else if (p ~ /^\.\.\/[^\/]+\//) { t = p; sub(/^\.\.\//, "", t); sub(/\/.*/, "", t) }
            else if (f ~ /^include\/rflex\// && p !~ /\//) { t = p; sub(/\.h$/, "", t) }
            if (t == "diag") t = "util"
            if (t != "" && t != m) print "I", m, t, f, p
        }' "$f"
done >"$tmp/incs"

awk -v allowfile="$allow" '
BEGIN {
    n = split("util deck model elem loads solve study output cli", mods, " ")
    split("0 1 2 3 3 4 5 6 7", lv, " ")
    for (i = 1; i <= n; i++) level[mods[i]] = lv[i]
    # the allow-list: "from -> to  # reason"
    while ((getline l < allowfile) > 0) {
        ln++
        sub(/#.*/, "", l)
        if (l ~ /^[ \t]*$/) continue
        k = split(l, w, " ")
        if (k != 3 || w[2] != "->") {
            printf "layering: %s:%d: expected \"from -> to  # reason\"\n", allowfile, ln
            bad++
            continue
        }
        allowed[w[1] " -> " w[3]] = 1
        alist[++nallow] = w[1] " -> " w[3]
    }
}
# the rule an edge a -> b breaks, or "" when the layering allows it
function broken(a, b) {
    if (!(a in level)) return "unknown module " a
    if (!(b in level)) return "unknown module " b
    if (a == "cli") return ""
    if ((a == "solve" || a == "loads") && b == "deck") return a " does not read the deck"
    if (level[b] > level[a]) return "back-edge: " b " is above " a
    if (level[b] == level[a] && !(a == "loads" && b == "elem"))
        return a " and " b " are on one level"
    return ""
}
function edge(a, b, what, ex,    e) {
    e = a " -> " b
    if (!(e in cnt)) { order[++ne] = e; from[e] = a; to[e] = b }
    cnt[e]++
    refs[e] = refs[e] "\n      " ex
    if (what == "sym") { nsym[e]++; if (!(e in exsym)) exsym[e] = ex }
    else { ninc[e]++; if (!(e in exinc)) exinc[e] = ex }
}
FILENAME ~ /syms$/ && $1 == "D" { if (!($3 in owner)) owner[$3] = $2; next }
FILENAME ~ /syms$/ && $1 == "U" { use[++nu] = $2 SUBSEP $3 SUBSEP $4; next }
FILENAME ~ /incs$/ { edge($2, $3, "inc", "#include \"" $5 "\" in " $4); next }
END {
    for (i = 1; i <= nu; i++) {
        split(use[i], u, SUBSEP)
        if (!(u[2] in owner) || owner[u[2]] == u[1]) continue
        k = u[1] SUBSEP u[2] SUBSEP u[3]
        if (k in seen) continue
        seen[k] = 1
        edge(u[1], owner[u[2]], "sym", u[2] " in " u[3])
    }
    # sort the edges by the levels of their ends (bubble sort: a dozen edges)
    for (i = 1; i <= ne; i++)
        for (j = ne; j > i; j--) {
            p = order[j - 1]; q = order[j]
            kp = sprintf("%d %s %d %s", 9 - level[from[p]], from[p], 9 - level[to[p]], to[p])
            kq = sprintf("%d %s %d %s", 9 - level[from[q]], from[q], 9 - level[to[q]], to[q])
            if (kq < kp) { order[j - 1] = q; order[j] = p }
        }
    print "layering: the module graph (edge, references: symbols + includes, an example)"
    for (i = 1; i <= ne; i++) {
        e = order[i]
        r = broken(from[e], to[e])
        mark = r == "" ? "" : (e in allowed ? "  [allow-listed: " r "]" : "  [FORBIDDEN: " r "]")
        printf "  %-16s %4d = %3d + %-3d e.g. %s%s\n", e, cnt[e], nsym[e] + 0, ninc[e] + 0,
               e in exsym ? exsym[e] : exinc[e], mark
        if (r != "") printf "    every reference:%s\n", refs[e]
        if (r != "" && !(e in allowed)) {
            fails[++nf] = sprintf("forbidden edge %s (%s), e.g. %s", e, r,
                                  e in exsym ? exsym[e] : exinc[e])
            if (e in exsym && e in exinc) fails[nf] = fails[nf] "; " exinc[e]
        }
    }
    for (i = 1; i <= nallow; i++) {
        e = alist[i]
        if (!(e in cnt))
            fails[++nf] = "edge " e " is gone: remove it from " allowfile
        else if (broken(from[e], to[e]) == "")
            fails[++nf] = "edge " e " keeps the layering: remove it from " allowfile
    }
    # cycles: a module that reaches itself (each needs an edge that breaks a rule)
    for (i = 1; i <= ne; i++) reach[from[order[i]], to[order[i]]] = 1
    for (k = 1; k <= n; k++)
        for (i = 1; i <= n; i++)
            if ((mods[i], mods[k]) in reach)
                for (j = 1; j <= n; j++)
                    if ((mods[k], mods[j]) in reach) reach[mods[i], mods[j]] = 1
    cyc = ""
    for (i = 1; i <= n; i++)
        if ((mods[i], mods[i]) in reach) cyc = cyc " " mods[i]
    print "layering: modules on a cycle:" (cyc == "" ? " none" : cyc)
    for (i = 1; i <= nf; i++) print "layering: " fails[i]
    nf += bad
    if (nf) {
        printf "layering: FAILED (%d problem%s; the rules: docs/layering.md)\n", nf, (nf > 1 ? "s" : "")
        exit 1
    }
    printf "layering: ok (%d edges, %d of them allow-listed in %s)\n", ne, nallow, allowfile
}' "$tmp/syms" "$tmp/incs"

#!/bin/sh
# clang-tidy on one source file (make lint runs it over src/, two at a time):
#   sh tests/tidy.sh FILE COMPILER-FLAGS...
# The checks are those of .clang-tidy, every finding an error. Findings named
# in .clang-tidy-suppress (lines "check-id:path  # why") are dropped; any other
# finding fails, and so does a clang-tidy that crashes or fails without a
# finding. The output of one file is printed at once,
# so that two running side by side do not interleave.
f=$1
shift
out=$(clang-tidy --quiet "$f" -- "$@" 2>&1)
rc=$?
printf '%s\n' "$out" | awk -v root="$(pwd)/" -v rc="$rc" -v list=.clang-tidy-suppress '
    BEGIN { # the suppression list
        while ((getline l < list) > 0) {
            sub(/#.*/, "", l)
            gsub(/[ \t]/, "", l)
            if (l != "") drop[l] = 1
        }
    }
    # a finding: /abs/path/file.c:LINE:COL: warning|error: message [check,...]
    /^[^ ]+:[0-9]+:[0-9]+: (warning|error): / {
        split($0, a, ":")
        path = a[1]
        if (index(path, root) == 1) path = substr(path, length(root) + 1)
        ids = $0
        sub(/.*\[/, "", ids)
        sub(/\][ \t]*$/, "", ids)
        n = split(ids, id, ",")
        skip = 0
        for (i = 1; i <= n; i++)
            if ((id[i] ":" path) in drop) skip = 1
        if (skip) dropped++
        else kept++
    }
    /Stack dump|PLEASE submit a bug report/ { crashed = 1 }
    /^[0-9]+ warnings? (generated|treated as errors)\.$/ { next }
    /^Error while processing / { next }
    { if (!skip) text = text $0 "\n" }
    END {
        if (kept > 0 || crashed || (rc != 0 && dropped == 0)) {
            printf "%s", text
            exit 1
        }
    }
'

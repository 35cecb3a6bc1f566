#!/bin/sh
# Runs each cmocka test program given by name (in build/tests/); prints each
# one's summary and a total, and fails when any test fails.
failed=0
total=0
for t in "$@"; do
    total=$((total + 1))
    echo "== $t"
    if ! "build/tests/$t"; then
        failed=$((failed + 1))
        echo "!! $t FAILED"
    fi
done
echo "== $((total - failed)) of $total test programs passed"
[ "$failed" -eq 0 ]

# Helpers of the CLI test scripts (sourced): counters, `expect` and `check`, a closing line.
passed=0
failed=0

# expect STATUS PATTERN -- COMMAND...: the command exits with STATUS (within two minutes) and
# its output matches PATTERN.
expect() {
    local status=$1 pattern=$2
    shift 3
    local output rc
    output=$(timeout 120 "$@" 2>&1)
    rc=$?
    if [[ $rc -eq $status ]] && grep -qE -- "$pattern" <<<"$output"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "FAIL: $* -> exit $rc (want $status), output:"
        sed 's/^/    /' <<<"$output" | head -20
        echo "    (wanted /$pattern/)"
    fi
}

check() { # check DESCRIPTION COMMAND...: the command succeeds
    local what=$1
    shift
    if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $what"; fi
}

finish() { # the closing line CTest's log shows, and the status
    echo "$passed passed, $failed failed"
    [[ $failed -eq 0 ]]
}

#!/usr/bin/env bash
# Runs every fuzz target for SECONDS (default 60) each. With cargo-fuzz installed: libFuzzer on
# the stable toolchain (RUSTC_BOOTSTRAP=1); without it: the proptest pass of tests/fuzz_inputs.rs
# with RMCT_FUZZ_CASES (default 20000) cases per target. Exits non-zero on the first crash.
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}"
targets=(design set_overrides study table_csv kt_kq_csv)
if cargo fuzz --version >/dev/null 2>&1; then
    for t in "${targets[@]}"; do
        mkdir -p "fuzz/corpus/$t"
        echo "== fuzz $t for ${secs}s"
        RUSTC_BOOTSTRAP=1 cargo fuzz run --fuzz-dir fuzz "$t" "fuzz/corpus/$t" "fuzz/seeds/$t" -- \
            -max_total_time="$secs" -rss_limit_mb=4096 -print_final_stats=1
    done
else
    echo "cargo-fuzz not installed: proptest pass instead"
    RMCT_FUZZ_CASES="${RMCT_FUZZ_CASES:-20000}" cargo test --release --test fuzz_inputs
fi

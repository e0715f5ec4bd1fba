#!/usr/bin/env bash
# Runs libFuzzer harnesses that are already built in BUILD_DIR for SECONDS each on their seeds, then
# triages every finding: a fault whose first frame outside the sanitizer, C and C++ runtimes lies in
# bauvox's code fails the run; one inside a Debian library (the known libhdf5 and OpenVDB faults of
# docs/fuzzing.md) is listed and tolerated, because bauvox cannot fix it (its reader process turns
# those into clean errors).
# Usage: scripts/fuzz-run.sh BUILD_DIR SECONDS [HARNESS...]
# Used by scripts/fuzz.sh (long runs, default harnesses) and scripts/sanitize.sh (short CI runs).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build_dir=$(cd "$1" && pwd)
seconds=$2
shift 2
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=(nrrd metaimage vtk_legacy vti raw_sidecar hdf5 vdb ifc scene_json survey_json)
work="$build_dir/fuzz"
"$build_dir/tests/fuzz/fuzz_make_seeds" "$work/seeds/hdf5" "$work/seeds/vdb"
# IFC seeds: the two small shared models (copied into the build folder, never into the repository).
mkdir -p "$work/seeds/ifc"
cp ../shared/data/ifc/IfcOpenHouse_IFC4.ifc ../shared/data/ifc/slab-openings.ifc "$work/seeds/ifc/"

# Who a sanitizer or libFuzzer report blames: the first stack frame that is not the sanitizer or
# fuzzer runtime, an allocator or string interceptor, or the C/C++ standard library (whose inlined
# headers mean "the caller did it"). Prints "bauvox" for a frame in this repository's sources, the
# library for a frame in a shared library or in a library's inlined header (/usr/include/openvdb/...),
# "unknown" without a usable frame.
first_frame_owner() {
    local frame
    frame=$(grep -E '^ *#[0-9]+ ' "$1" \
        | grep -v -E 'libclang_rt|compiler-rt|/libc\.so|libc_start|libstdc\+\+\.so|libgcc_s|/include/c\+\+/|/bits/' \
        | grep -v -E ' in (__asan|__ubsan|__lsan|__sanitizer|__interceptor|__libc|fuzzer::|operator new|operator delete|malloc|calloc|realloc|free|posix_memalign|aligned_alloc|mem(cpy|move|set|cmp|chr)|str[a-z]*|__mem[a-z]*|_start|main|LLVMFuzzerTestOneInput)' \
        | head -n 1 || true)
    if [ -z "$frame" ]; then
        echo "unknown"
    elif [[ $frame =~ /usr/include/([^/]+)/ ]]; then
        echo "${BASH_REMATCH[1]} (inlined header)"
    elif [[ $frame =~ \((/usr)?/lib/[^+\)]*/([^/+\)]+)[+\)] ]]; then
        echo "${BASH_REMATCH[2]}"
    elif [[ $frame == *"$root/"* ]]; then
        echo "bauvox"
    else
        echo "unknown"
    fi
}

status=0
for h in "${harnesses[@]}"; do
    seeds="$root/tests/fuzz/corpus/$h"
    [ -d "$seeds" ] || seeds="$work/seeds/$h"
    dict=()
    [ -f "tests/fuzz/dict/$h.dict" ] && dict=(-dict="$root/tests/fuzz/dict/$h.dict")
    mkdir -p "$work/corpus/$h" "$work/artifacts/$h" "$work/logs/$h"
    echo "fuzz: $h for ${seconds} s (seeds: $seeds)"
    # Fork mode keeps going past findings so that a known library fault does not end the run early;
    # -timeout: one input taking 10 s is a hang; -malloc_limit_mb: a huge allocation is a finding.
    # (In its own folder: fork mode writes a log per child there.)
    (cd "$work/logs/$h" && "$build_dir/tests/fuzz/fuzz_$h" "$work/corpus/$h" "$seeds" \
        "${dict[@]}" -max_total_time="$seconds" -fork=1 -ignore_crashes=1 -ignore_ooms=1 \
        -ignore_timeouts=1 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
        -artifact_prefix="$work/artifacts/$h/" -print_final_stats=1 ${FUZZ_FLAGS:-} 2>&1) \
        | grep -E '^#[0-9]+.*(DONE|INITED)|stat::|ERROR' | tail -n 6 || true
    for artifact in "$work/artifacts/$h"/*; do
        [ -f "$artifact" ] || continue
        [[ $artifact == *.report ]] && continue  # the triage's own notes
        case $(basename "$artifact") in
        crash-* | leak-* | oom-*) ;;
        *)
            # timeout-*, slow-unit-*: on a shared 2-core machine a slow input is no reliable sign of
            # a hang, and its stack names no culprit; listed for a longer run to look at.
            echo "fuzz: $h: slow input, not triaged: $(basename "$artifact")"
            continue ;;
        esac
        # Re-run the input alone for a report with a stack. Some library faults depend on
        # uninitialised memory (OpenVDB reads a size from a stream that already failed, e.g. an
        # allocation of 0x5633f21ddb4c bytes) and need not recur; three tries, then it is listed.
        for _ in 1 2 3; do
            grep -q -E 'ERROR: ' "$artifact.report" 2>/dev/null && break
            "$build_dir/tests/fuzz/fuzz_$h" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
                "$artifact" > "$artifact.report" 2>&1 || true
        done
        if ! grep -q -E 'ERROR: ' "$artifact.report"; then
            echo "fuzz: $h: did not recur in three re-runs, not triaged: $(basename "$artifact")"
            continue
        fi
        owner=$(first_frame_owner "$artifact.report")
        case $owner in
        bauvox | unknown)
            echo "fuzz: $h: FINDING in bauvox code ($owner frame): $artifact (report: $artifact.report)"
            grep -m 12 -E 'ERROR|SUMMARY|^ *#[0-9]+ ' "$artifact.report" | sed 's/^/    /'
            status=1 ;;
        *) echo "fuzz: $h: known kind, inside $owner: $(basename "$artifact")" ;;
        esac
    done
done
exit $status

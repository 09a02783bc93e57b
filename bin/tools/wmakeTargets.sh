# vibroBed: build a list of wmake targets in order, logging each one.
# Sourced by Allwmake and tests/Allwmake; expects the project environment.
#   vibrobedBuild <logDir> <jobs> <target>...
# A target is a folder with Make/ (library when Make/files names LIB, else an
# executable) or with its own Allwmake.  Stops at the first failure, printing
# the end of its log and the log's path.

vibrobedBuild() {
    local logDir="$1" jobs="$2"; shift 2
    mkdir -p "$logDir"
    local target name log kind t0
    for target in "$@"; do
        name=$(echo "${target#"$VIBROBED_DIR"/}" | tr '/' '_')
        log="$logDir/$name.log"
        if [ -d "$target/Make" ]; then
            if grep -q '^ *LIB *=' "$target/Make/files"; then kind=libso; else kind=""; fi
            t0=$SECONDS
            printf '  %-60s ' "${target#"$VIBROBED_DIR"/}"
            if ( cd "$target" && wmake $jobs $kind ) > "$log" 2>&1 \
               && ! grep -qE '(^|[^a-z])[Ee]rror[: ]|undefined reference' "$log"
            then
                echo "ok ($((SECONDS - t0)) s)"
            else
                echo "FAILED"
                echo "---- last lines of $log" >&2
                grep -nE 'error|Error|undefined reference' "$log" | head -n 15 >&2
                tail -n 5 "$log" >&2
                echo "---- full log: $log" >&2
                return 1
            fi
        elif [ -x "$target/Allwmake" ]; then
            ( cd "$target" && ./Allwmake $jobs ) || return 1
        fi
    done
}

#!/usr/bin/env bash
# Instructions executed (callgrind Ir, load-independent) by the same command under two binaries.
# usage: bench/callgrind_ab.sh BIN_A BIN_B -- dogfight-args...   (needs valgrind)
# Prints the command, instructions under A and under B, and B/A - 1.
A=$1; B=$2; shift 3
for bin in $A $B; do
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$@" >/dev/null 2>"${TMPDIR:-/tmp}/callgrind_ab.err"
  grep -oE "refs: +[0-9,]+" "${TMPDIR:-/tmp}/callgrind_ab.err" | tr -d ', ' | cut -d: -f2
done | paste -sd' ' | awk -v c="$*" '{printf "%-70s %14.0f %14.0f %+.2f%%\n", substr(c,1,70), $1, $2, 100*($2/$1-1)}'

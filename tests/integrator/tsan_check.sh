#!/bin/sh
# Runs a ThreadSanitizer build and classifies its data-race reports. libgomp is not
# built with TSan, so the fork/join of a parallel region is invisible to it: it reports
# "races" between the serial code before/after the region (frame #0 outside the
# outlined *_omp_fn.*) and the team inside it. Those are false positives. A report
# whose two accesses are both inside the parallel region (both frames #0 in _omp_fn)
# would be a race between team members: that fails. With --strict any report fails.
# Usage: tsan_check.sh [--strict] EXECUTABLE
set -u
strict=0
if [ "$1" = "--strict" ]; then strict=1; shift; fi
log=$(mktemp)
TSAN_OPTIONS="halt_on_error=0 exitcode=0 report_signal_unsafe=0" "$1" >"$log" 2>&1
rc=$?
cat "$log" | grep -v '^    #[1-9]' | head -60
awk -v strict=$strict '
  /WARNING: ThreadSanitizer: data race/ { n++; in_r = 1; got = 0; next }
  in_r && /^    #0 / { f[got++] = $0; if (got == 2) { in_r = 0;
      if (f[0] ~ /_omp_fn/ && f[1] ~ /_omp_fn/) team++; else forkjoin++ } }
  /WARNING: ThreadSanitizer:/ && !/data race/ { other++ }
  END {
    printf "tsan: %d data-race reports: %d fork/join edges of libgomp (false positives), %d inside the parallel region; %d other reports\n", n, forkjoin, team, other
    if (team > 0 || other > 0 || (strict && n > 0)) exit 1
  }' "$log"
res=$?
rm -f "$log"
[ $rc -eq 0 ] || { echo "program failed ($rc)"; exit 1; }
exit $res

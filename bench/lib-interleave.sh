# Sourced by bench/run-delaunay.sh and bench/run-recon.sh (not a bench of its
# own: scripts/bench.sh runs bench/run-*.sh only). Runs the tools of one input
# in alternation, each in its own process kept alive and warm:
#
#   tool_start NAME CMD...   start CMD (a driver's `serve` mode, bench_repeat.h)
#                            and wait until its warm-up is done
#   tools_rounds R NAME...   R rounds; round r takes one sample of every tool,
#                            in the given order when r is odd and in reverse
#                            when r is even (A B, B A, A B, ...), so a slow
#                            phase of the shared machine falls on all of them
#   tool_end NAME            stop the tool (once; again is a no-op); its summary line
#                            goes to TOOL_LAST[NAME], empty when the tool failed
#
# A sample's times per run are appended to TOOL_CPU[NAME] and TOOL_WALL[NAME]
# (space-separated, one value per round). A tool whose process fails is marked
# in TOOL_FAILED[NAME] and left out of the later rounds; its stderr is in
# "$BENCH_TMP/NAME.err".
#
# Every tool of a bench runs pinned to the same one CPU (taskset), so the
# tools compare on the same core: unpinned, the scheduler kept each idle-
# waiting tool on its own vCPU of this VM, and the ours/CGAL ratio of a scan
# moved by up to 1.4x between runs minutes apart (blobby 2.30-3.21x in three
# runs) while pinned runs agreed within 10% (2.21-2.33x; docs/benchmarks.md,
# session 10). CRUSTFILL_BENCH_CPU=N picks the CPU (default: the last one
# this shell may run on), =none leaves placement to the scheduler. A tool
# pinned so sees one CPU: ours resolves threads = 0 to the affinity mask
# (core/src/parallel.h), so it runs on one thread, as CGAL does.
BENCH_TMP="$(mktemp -d)"
BENCH_CPU="${CRUSTFILL_BENCH_CPU:-$(sed -n 's/^Cpus_allowed_list:[[:space:]]*//p' /proc/self/status 2>/dev/null | tr ',-' '\n\n' | tail -n 1)}"
BENCH_PIN=()
if [ -n "$BENCH_CPU" ] && [ "$BENCH_CPU" != none ] && command -v taskset >/dev/null 2>&1; then
  BENCH_PIN=(taskset -c "$BENCH_CPU")
fi
trap 'rm -rf "$BENCH_TMP"' EXIT
declare -A TOOL_PID TOOL_IN TOOL_OUT TOOL_CPU TOOL_WALL TOOL_LAST TOOL_FAILED

tool_start() {
  local name="$1" fd line
  shift
  rm -f "$BENCH_TMP/$name.in" "$BENCH_TMP/$name.out"
  mkfifo "$BENCH_TMP/$name.in" "$BENCH_TMP/$name.out"
  "${BENCH_PIN[@]}" "$@" <"$BENCH_TMP/$name.in" >"$BENCH_TMP/$name.out" 2>"$BENCH_TMP/$name.err" &
  TOOL_PID[$name]=$!
  exec {fd}>"$BENCH_TMP/$name.in"
  TOOL_IN[$name]=$fd
  exec {fd}<"$BENCH_TMP/$name.out"
  TOOL_OUT[$name]=$fd
  TOOL_CPU[$name]=""
  TOOL_WALL[$name]=""
  TOOL_LAST[$name]=""
  TOOL_FAILED[$name]=""
  if ! IFS= read -r line <&"${TOOL_OUT[$name]}" || [ "${line%% *}" != ready ]; then
    TOOL_FAILED[$name]=1
    tool_end "$name"
    return 1
  fi
}

tool_sample() {
  local name="$1" line cpu wall
  [ -z "${TOOL_FAILED[$name]}" ] || return 1
  if ! echo sample >&"${TOOL_IN[$name]}" 2>/dev/null ||
    ! IFS= read -r line <&"${TOOL_OUT[$name]}" || [ "${line%% *}" != sample ]; then
    TOOL_FAILED[$name]=1
    return 1
  fi
  cpu="$(sed -n 's/.* cpums=\([^ ]*\).*/\1/p' <<<"$line")"
  wall="$(sed -n 's/.* ms=\([^ ]*\).*/\1/p' <<<"$line")"
  TOOL_CPU[$name]+="${TOOL_CPU[$name]:+ }$cpu"
  TOOL_WALL[$name]+="${TOOL_WALL[$name]:+ }$wall"
}

tools_rounds() {
  local rounds="$1" r i
  shift
  local names=("$@")
  for ((r = 1; r <= rounds; r++)); do
    if ((r % 2)); then
      for ((i = 0; i < ${#names[@]}; i++)); do tool_sample "${names[i]}" || true; done
    else
      for ((i = ${#names[@]} - 1; i >= 0; i--)); do tool_sample "${names[i]}" || true; done
    fi
  done
}

tool_end() {
  local name="$1" line="" fdIn="${TOOL_IN[$1]}" fdOut="${TOOL_OUT[$1]}"
  [ -n "${TOOL_PID[$name]:-}" ] || return 0  # already ended
  echo end >&"$fdIn" 2>/dev/null || true
  exec {fdIn}>&-
  while IFS= read -r line <&"$fdOut"; do TOOL_LAST[$name]="$line"; done
  exec {fdOut}<&-
  wait "${TOOL_PID[$name]}" || TOOL_FAILED[$name]=1
  TOOL_PID[$name]=""
  [ -z "${TOOL_FAILED[$name]}" ] || TOOL_LAST[$name]=""
}

# ratio_stats NUM DEN: the per-round ratios NUM[r] / DEN[r] of two lists of
# one value per round, as "median min max" (rounds where either is missing
# are left out); prints nothing when no round has both.
ratio_stats() {
  awk -v a="$1" -v b="$2" 'BEGIN {
    n = split(a, x, " "); m = split(b, y, " "); k = 0
    for (i = 1; i <= n && i <= m; i++) if (y[i] > 0) r[++k] = x[i] / y[i]
    if (k == 0) exit
    for (i = 2; i <= k; i++) for (j = i; j > 1 && r[j - 1] > r[j]; j--) { t = r[j]; r[j] = r[j - 1]; r[j - 1] = t }
    med = k % 2 ? r[(k + 1) / 2] : (r[k / 2] + r[k / 2 + 1]) / 2
    printf "%.4f %.4f %.4f\n", med, r[1], r[k] }'
}

# ratio_cell NUM DEN: "1.23x (1.10-1.31)", the median of the per-round ratios
# and their range; "-" when there is none.
ratio_cell() {
  local s
  s="$(ratio_stats "$1" "$2")"
  if [ -z "$s" ]; then
    echo "-"
  else
    awk -v s="$s" 'BEGIN { split(s, v, " "); printf "%.2fx (%.2f-%.2f)", v[1], v[2], v[3] }'
  fi
}

#!/usr/bin/env bash
# Fault injection on a real training run (issue 17): SIGKILLs at random moments, each followed by --resume auto,
# must end bit-identical to an uninterrupted run; kills during checkpoint writes must lose nothing; a full disk and a
# read-only output folder must exit 1 naming the file or folder and the reason, with the previous checkpoint intact.
#   bash tests/faults/run_faults.sh [--kills N] [--write-kills N] [--build DIR] [--keep]
# Defaults: 100 random kills (that met a running process), 10 kills during checkpoint writes, build/. The disk cases mount small tmpfs folders and
# need root (CAP_SYS_ADMIN); without it they are skipped, saying so. Prints one line per kill (with its UTC time),
# one line per check and a summary;
# exits 1 when a check fails. Only processes this script started are killed, by their pid.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
kills=100
write_kills=10
build="$root/build"
keep=0
while [ $# -gt 0 ]; do
  case "$1" in
    --kills) kills="$2"; shift 2 ;;
    --write-kills) write_kills="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "run_faults.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
hf="$build/headforge"
[ -x "$hf" ] || { echo "run_faults.sh: no $hf (build first)" >&2; exit 2; }
config="$root/tests/faults/small.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/hf-faults.XXXXXX")"
mounts=()
cleanup() {
  for m in "${mounts[@]}"; do umount "$m" 2>/dev/null || true; done
  if [ "$keep" = 0 ]; then rm -rf "$work"; else echo "kept $work"; fi
}
trap cleanup EXIT
export HEADFORGE_THREADS=1  # bit-identical results need one thread count; 1 keeps the kills cheap
failures=0
pass() { echo "PASS $*"; }
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

# What must match between two runs: the stored state of the final checkpoint (parameters' hash, counters, optimiser
# counters and scalars, random streams, tensors' shapes), without the wall-clock fields.
fingerprint() {
  "$hf" info "$1" --json | sed -E 's/"(elapsed_s|time_s|git_revision|path)": *("[^"]*"|[-0-9.e+]+),?//g'
}
# The steps of stats.jsonl, one a line.
stat_steps() { sed -E 's/.*"step":([0-9]+).*/\1/' "$1"; }

# The checkpoint temp files of folder $1, one a line.
temp_files() { compgen -G "$1/checkpoints/.*.tmp.*" || true; }
# Whether folder $1 holds a checkpoint temp file not listed in $2: one a kill left behind stays until the next run
# removes it at its start, so only a new one shows a write in progress. Bash only, no fork: it polls a running write.
new_temp_file() {
  local f
  for f in "$1"/checkpoints/.*.tmp.*; do
    [ -e "$f" ] && [[ $'\n'"$2"$'\n' != *$'\n'"$f"$'\n'* ]] && return 0
  done
  return 1
}

# Random sleep in [0, max_ms) milliseconds.
sleep_ms() {
  local ms=$(((RANDOM * 32768 + RANDOM) % $1))
  sleep "$((ms / 1000)).$(printf '%03d' $((ms % 1000)))"
}

# ---- the reference: one uninterrupted run
start=$(date +%s.%N)
"$hf" train "$config" --out "$work/straight" --quiet >/dev/null
duration_ms=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%d", (e - s) * 1000 }')
reference="$(fingerprint "$work/straight/checkpoints/latest.h5")"
echo "reference run: $duration_ms ms, $(grep -o '"params_sha256": *"[0-9a-f]*"' <<<"$reference")"
[ "$duration_ms" -gt 0 ] || duration_ms=1

# ---- N SIGKILLs at random moments (uniform over the uninterrupted run's length), each followed by --resume auto
run="$work/killed"
landed=0 finished_early=0 mid_write=0
# Until N kills have met a running process (a run that ends before its kill does not count), at most 3N tries.
for ((i = 1; landed < kills && i <= 3 * kills; i++)); do
  stale="$(temp_files "$run")"
  "$hf" train "$config" --out "$run" --resume auto --quiet >/dev/null 2>"$work/err" &
  pid=$!
  sleep_ms "$duration_ms"
  what="finished before its kill"
  if kill -KILL "$pid" 2>/dev/null; then landed=$((landed + 1)); what="kill $landed"; else finished_early=$((finished_early + 1)); fi
  wait "$pid" 2>/dev/null || true
  new_temp_file "$run" "$stale" && { mid_write=$((mid_write + 1)); what="$what, inside a write"; }
  # One line a try, with the time, so that a failure can be placed beside whatever else ran on the machine.
  echo "try $i $(date -u +%H:%M:%S.%N | cut -c1-12): $what"
  if [ -f "$run/checkpoints/latest.h5" ] && ! "$hf" info "$run/checkpoints/latest.h5" >/dev/null 2>"$work/info_err"; then
    fail "kill $i left an unreadable latest.h5 ($(date -u +%H:%M:%S); $hf modified $(date -u -r "$hf" +%H:%M:%S)): $(head -c 400 "$work/info_err")"
  fi
  # A finished run starts over, so that every kill meets a run in progress.
  if [ -f "$run/checkpoints/ckpt-600.h5" ]; then
    [ "$(fingerprint "$run/checkpoints/ckpt-600.h5")" = "$reference" ] || fail "kill $i: a finished run differs"
    rm -rf "$run"
  fi
done
"$hf" train "$config" --out "$run" --resume auto --quiet >/dev/null
if [ "$(fingerprint "$run/checkpoints/latest.h5")" = "$reference" ]; then
  pass "$landed SIGKILLs at random moments ($mid_write left a temp file of a checkpoint write; $finished_early runs ended before their kill), each resumed with --resume auto: final checkpoint identical to the uninterrupted run"
else
  fail "after $landed kills the resumed run differs from the uninterrupted one"
  diff <(echo "$reference" | tr ',' '\n') <(fingerprint "$run/checkpoints/latest.h5" | tr ',' '\n') | head -20 || true
fi
if [ "$(stat_steps "$run/stats.jsonl")" = "$(stat_steps "$work/straight/stats.jsonl")" ]; then
  pass "stats.jsonl holds the same ticks as the uninterrupted run's"
else
  fail "stats.jsonl ticks differ"
fi

# ---- kills during checkpoint writes: wait for a checkpoint temp file, then kill at once
run="$work/write-killed"
caught=0
for ((i = 1; i <= write_kills; i++)); do
  stale="$(temp_files "$run")"
  "$hf" train "$config" --out "$run" --resume auto --quiet >/dev/null 2>&1 &
  pid=$!
  got=0
  for ((t = 0; t < 200000; t++)); do
    if new_temp_file "$run" "$stale"; then kill -KILL "$pid" 2>/dev/null && got=1; break; fi
    kill -0 "$pid" 2>/dev/null || break
  done
  [ "$got" = 1 ] || kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  if [ "$got" = 1 ] && new_temp_file "$run" "$stale"; then caught=$((caught + 1)); fi
  echo "write kill $i $(date -u +%H:%M:%S.%N | cut -c1-12): $([ "$got" = 1 ] && echo "inside a write" || echo "no write met")"
  if [ -f "$run/checkpoints/latest.h5" ] && ! "$hf" info "$run/checkpoints/latest.h5" >/dev/null 2>"$work/info_err"; then
    fail "write kill $i left an unreadable latest.h5 ($(date -u +%H:%M:%S)): $(head -c 400 "$work/info_err")"
  fi
  [ -f "$run/checkpoints/ckpt-600.h5" ] && rm -rf "$run"
done
"$hf" train "$config" --out "$run" --resume auto --quiet >/dev/null
leftover=$(compgen -G "$run/checkpoints/.*.tmp.*" || true)
if [ "$(fingerprint "$run/checkpoints/latest.h5")" = "$reference" ] && [ -z "$leftover" ]; then
  pass "$caught of $write_kills kills landed inside a checkpoint write (temp file present); resumed: identical, no temp file left"
else
  fail "kills during checkpoint writes: the resumed run differs or left $leftover"
fi

# ---- full disk and read-only folder (tmpfs mounts; root only)
probe="$work/probe"
mkdir -p "$probe"
if mount -t tmpfs -o size=64k tmpfs "$probe" 2>/dev/null; then
  umount "$probe"
  # Full disk: a 160 KiB tmpfs holds a few checkpoints; keep_last is large so the run fills it.
  disk="$work/full"
  mkdir -p "$disk"
  mount -t tmpfs -o size=160k tmpfs "$disk"
  mounts+=("$disk")
  set +e
  "$hf" train "$config" train.keep_last=1000 --out "$disk/run" --quiet >/dev/null 2>"$work/err"
  rc=$?
  set -e
  msg="$(cat "$work/err")"
  latest_ok=0
  "$hf" info "$disk/run/checkpoints/latest.h5" >/dev/null 2>&1 && latest_ok=1
  temps=$(compgen -G "$disk/run/checkpoints/.*.tmp.*" || true)
  if [ "$rc" = 1 ] && grep -q '^headforge: error: .*no space left on device' <<<"$msg" && [ "$(wc -l <<<"$msg")" = 1 ] &&
     [ "$latest_ok" = 1 ] && [ -z "$temps" ]; then
    pass "full disk: exit 1, '$msg'; latest.h5 loads; no temp file"
  else
    fail "full disk: exit $rc, '$msg', latest loads: $latest_ok, temps: $temps"
  fi
  for f in "$disk"/run/checkpoints/ckpt-*.h5; do
    "$hf" info "$f" >/dev/null 2>&1 || fail "full disk: $f does not load"
  done
  umount "$disk"
  mounts=()

  # Read-only folder: a run with checkpoints, its folder then remounted read-only, resumed for more steps.
  ro="$work/ro"
  mkdir -p "$ro"
  mount -t tmpfs -o size=8m tmpfs "$ro"
  mounts+=("$ro")
  "$hf" train "$config" train.steps=20 --out "$ro/run" --quiet >/dev/null
  before="$(fingerprint "$ro/run/checkpoints/latest.h5")"
  mount -o remount,ro "$ro"
  set +e
  "$hf" train "$config" train.steps=40 --out "$ro/run" --resume auto --quiet >/dev/null 2>"$work/err"
  rc=$?
  "$hf" train "$config" --out "$ro/new-run" --quiet >/dev/null 2>"$work/err2"
  rc2=$?
  set -e
  msg="$(cat "$work/err")" msg2="$(cat "$work/err2")"
  if [ "$rc" = 1 ] && grep -q "^headforge: error: .*$ro/run.*Read-only file system" <<<"$msg" && [ "$(wc -l <<<"$msg")" = 1 ] &&
     [ "$(fingerprint "$ro/run/checkpoints/latest.h5")" = "$before" ]; then
    pass "read-only run folder: exit 1, '$msg'; the checkpoint is unchanged"
  else
    fail "read-only run folder: exit $rc, '$msg'"
  fi
  if [ "$rc2" = 1 ] && grep -q "^headforge: error: .*$ro/new-run.*Read-only file system" <<<"$msg2" && [ "$(wc -l <<<"$msg2")" = 1 ]; then
    pass "read-only parent folder: exit 1, '$msg2'"
  else
    fail "read-only parent folder: exit $rc2, '$msg2'"
  fi
  umount "$ro"
  mounts=()
else
  echo "SKIP full disk and read-only folder: cannot mount a tmpfs here (needs root with CAP_SYS_ADMIN)"
fi

echo "faults: $failures failed"
[ "$failures" = 0 ]

#!/usr/bin/env bash
# CLI tests of `facemap train` (ALGORITHM.md §7, issue 4):
#   kill-resume: a run killed with SIGKILL part-way and resumed ends byte for byte as the
#                uninterrupted run (CSV, best parameters, mapping table, checkpoint).
#   threads:     --threads 1 and --threads 2 write the same bytes.
#   continue:    a finished run continued with more iterations equals the longer run.
#   interrupt:   SIGTERM (as Ctrl-C) stops after the current iteration with exit code 1 and a
#                hint; resuming ends as the uninterrupted run.
# Usage: train_kill_resume.sh FACEMAP WORK_DIR MODE
set -euo pipefail
facemap=$1
work=$2
mode=$3
rm -rf "$work"
mkdir -p "$work"
run=(candide3 waters --region mouth --particles 12 --swarms 3 --seed 7)
outputs=(history.csv best-parameters.json mapping-table.json mapping-table.csv training-result.json
  checkpoint.json)

fail() { echo "FAIL: $*" >&2; exit 1; }
same() {  # same DIR_A DIR_B: every output file identical
  for f in "${outputs[@]}"; do
    cmp "$1/$f" "$2/$f" || fail "$f differs between $1 and $2"
  done
}
iteration_of() {  # the iteration a checkpoint was saved at
  grep -o '^ "iteration": [0-9]*' "$1/checkpoint.json" | grep -o '[0-9]*$'
}

case "$mode" in
kill-resume)
  "$facemap" train "${run[@]}" --iterations 40 --threads 2 -o "$work/full" >/dev/null 2>&1
  "$facemap" train "${run[@]}" --iterations 40 --threads 1 -o "$work/killed" \
    >/dev/null 2>"$work/killed.log" &
  pid=$!
  # Wait for iteration 5 to be reported (its checkpoint is written before the line).
  until grep -q 'iteration \([5-9]\|[1-9][0-9]\)/40' "$work/killed.log" 2>/dev/null; do
    kill -0 "$pid" 2>/dev/null || fail "training ended before it could be killed"
    sleep 0.01
  done
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null && fail "the killed training exited normally"
  at=$(iteration_of "$work/killed")
  [ "$at" -ge 5 ] && [ "$at" -lt 40 ] || fail "killed at iteration $at, not part-way"
  [ ! -e "$work/killed/best-parameters.json" ] || fail "a killed run has final results"
  grep -q '"format": "facemap.training-checkpoint"' "$work/killed/checkpoint.json" ||
    fail "the checkpoint left by the kill is not a whole document"
  echo "killed at iteration $at of 40"
  "$facemap" train --resume "$work/killed" --threads 2 >/dev/null 2>&1
  same "$work/full" "$work/killed"
  ;;
threads)
  "$facemap" train "${run[@]}" --iterations 8 --threads 1 -o "$work/one" >/dev/null 2>&1
  # From a folder holding entries named like the shipped faces: the names still mean the
  # shipped faces (and are recorded as names), as for every other command.
  mkdir -p "$work/cwd/waters" && touch "$work/cwd/candide3"
  (cd "$work/cwd" && "$facemap" train "${run[@]}" --iterations 8 --threads 2 -o "$work/two" \
    >/dev/null 2>&1) || fail "training beside files named like the shipped faces"
  same "$work/one" "$work/two"
  # The best parameters are a document `facemap map --params` reads.
  grep -q '"format": "facemap.mapping-parameters"' "$work/one/best-parameters.json" ||
    fail "best-parameters.json is not a facemap.mapping-parameters document"
  "$facemap" map candide3 waters --region mouth --params "$work/one/best-parameters.json" \
    -o "$work/one/remapped.json" >/dev/null 2>&1 || fail "facemap map cannot read the best parameters"
  fitness() { grep -o '"fitness": [-0-9.e]*' "$1" | head -1; }
  [ "$(fitness "$work/one/remapped.json")" = "$(fitness "$work/one/mapping-table.json")" ] ||
    fail "facemap map gives another fitness for the trained parameters"
  ;;
continue)
  "$facemap" train "${run[@]}" --pso original --iterations 12 -o "$work/long" >/dev/null 2>&1
  "$facemap" train "${run[@]}" --pso original --iterations 5 -o "$work/short" >/dev/null 2>&1
  [ "$(iteration_of "$work/short")" = 5 ] || fail "the short run did not stop at 5"
  "$facemap" train --resume "$work/short" --iterations 12 >/dev/null 2>&1
  same "$work/long" "$work/short"
  # Refusals: an existing run directory, fewer iterations than done.
  if "$facemap" train "${run[@]}" --iterations 5 -o "$work/short" >/dev/null 2>&1; then
    fail "a second run was started in an existing run directory"
  fi
  if "$facemap" train --resume "$work/short" --iterations 3 >/dev/null 2>&1; then
    fail "a resume with fewer iterations than done was accepted"
  fi
  ;;
interrupt)
  "$facemap" train "${run[@]}" --iterations 40 -o "$work/full" >/dev/null 2>&1
  "$facemap" train "${run[@]}" --iterations 40 --threads 1 -o "$work/stopped" \
    >/dev/null 2>"$work/stopped.log" &
  pid=$!
  until grep -q 'iteration \([3-9]\|[1-9][0-9]\)/40' "$work/stopped.log" 2>/dev/null; do
    kill -0 "$pid" 2>/dev/null || fail "training ended before it could be stopped"
    sleep 0.01
  done
  kill -TERM "$pid"
  code=0
  wait "$pid" || code=$?
  [ "$code" = 1 ] || fail "a stopped training exited with $code, expected 1"
  grep -q "continue with: facemap train --resume" "$work/stopped.log" || fail "no resume hint"
  at=$(iteration_of "$work/stopped")
  [ "$at" -lt 40 ] || fail "the run was not stopped part-way"
  echo "stopped at iteration $at of 40"
  "$facemap" train --resume "$work/stopped" >/dev/null 2>&1
  same "$work/full" "$work/stopped"
  ;;
*)
  fail "unknown mode $mode"
  ;;
esac
echo "ok: $mode"

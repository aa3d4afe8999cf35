#!/usr/bin/env bash
# A long training run that survives the session: resumes from DIR/checkpoint.json
# when one exists, and commits DIR (checkpoint, stats, champion) to git every
# COMMIT_EVERY seconds so that a later session can resume exactly.
#   [POPULATION=150] [EPISODE_SECONDS=10] scripts/train-long.sh TASK SEED DIR [WORKERS] [-- EXTRA TRAIN ARGS, e.g. --lead FILE]
#   RECIPE=walker scripts/train-long.sh walker SEED DIR [WORKERS]     (a training recipe, public/recipes/)
set -uo pipefail
task="$1"; seed="$2"; dir="$3"; workers="${4:-2}"
shift $(( $# < 4 ? $# : 4 )); [ "${1:-}" = "--" ] && shift
extra=("$@")
every="${COMMIT_EVERY:-600}"
cd "$(dirname "$0")/.."
mkdir -p "$dir"
if [ -n "${RECIPE:-}" ]; then
  # A recipe run (public/recipes/$RECIPE.json or a file): TASK is only a label for the commits.
  args=(train --recipe "$RECIPE" --seed "$seed" --workers "$workers" --out "$dir" --quiet)
  [ -f "$dir/checkpoint.json" ] && args=(train --resume --workers "$workers" --out "$dir" --quiet)
else
  args=(train --task "$task" --seed "$seed" --population "${POPULATION:-150}" --generations 300 --seconds "${EPISODE_SECONDS:-10}" --workers "$workers" --out "$dir" --quiet)
  if [ -f "$dir/checkpoint.json" ]; then args+=(--resume); else args+=("${extra[@]}"); fi
fi
node bin/arachne.mjs "${args[@]}" >> "$dir/train.log" 2>&1 &
pid=$!
commit() {
  [ -f "$dir/checkpoint.json" ] || return 0
  gen=$(node -e "const s=require('./$dir/stats.json');console.log(s.length)" 2>/dev/null || echo '?')
  for i in 1 2 3 4 5; do
    git add "$dir" 2>/dev/null && git commit -q -m "training: $task seed $seed, checkpoint after $gen generations" -- "$dir" 2>/dev/null && return 0
    sleep 3
  done
}
# Stopping this script stops the run: the launcher passes SIGTERM on to the CLI, which ends at once;
# the checkpoint of the last whole generation is on disk, and it is committed before exiting.
# (Killing only the `node bin/arachne.mjs` launcher with SIGKILL would leave the CLI running.)
stop() { kill -TERM "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; commit; exit 0; }
trap stop INT TERM
while kill -0 "$pid" 2>/dev/null; do
  sleep "$every" & wait $!
  commit
done
commit

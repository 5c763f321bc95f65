#!/usr/bin/env bash
#SBATCH --job-name=snn-nav-sweep
#SBATCH --cpus-per-task=4
#
# An `snn-nav sweep` study on a Slurm cluster: a job array of N tasks, task
# K running shard K/N of the study, then a merge job that starts once every
# task has succeeded (--dependency=afterok) and writes the study's table
# and JSON, the same as one unsharded run would print and write.
#
# Run it on a login node; it submits itself (sbatch runs this same file
# for each task and for the merge).

set -euo pipefail

usage() {
    cat <<'EOF'
usage: scripts/slurm-sweep.sh -n SHARDS -o DIR [-b SNN_NAV] [-s 'SBATCH OPTIONS'] [--dry-run] -- SWEEP-OPTIONS...

  -n SHARDS    tasks in the job array (at most the cluster's MaxArraySize,
               1001 unless configured); the study's runs (settings x seeds)
               are dealt out round robin, run i to shard (i mod SHARDS) + 1
  -o DIR       where the shards, logs and results go; on a file system that
               every compute node sees
  -b SNN_NAV   the snn-nav binary (default: snn-nav on PATH); the same build
               must run every shard and the merge (the merge checks the version
               and the built-in parameter files)
  -s OPTIONS   more sbatch options for both jobs, e.g.
               '--partition=cpu --time=02:00:00 --cpus-per-task=8'
  --dry-run    print the sbatch commands instead of submitting them
  SWEEP-OPTIONS  the study, as `snn-nav sweep` takes it (--seeds, --grid,
               -p, --params-file, --baselines); not --shard, --out, --json

Writes DIR/shard-K.json and DIR/shard-K.log (K = 1..SHARDS), then
DIR/table.txt (the table), DIR/sweep.json (the --json) and DIR/merge.log.
Each task runs `snn-nav sweep` on the CPUs Slurm gives it
(--cpus-per-task, 4 unless -s says otherwise).

example:
  scripts/slurm-sweep.sh -n 30 -o /scratch/$USER/turn-gain -s '--time=01:00:00' -- \
      --seeds 10 --baselines --grid 'brain:decoding.turn_gain=10,20,30'
EOF
}

die() {
    echo "slurm-sweep.sh: $*" >&2
    exit 1
}

# Inside Slurm: one array task, or the merge.
case "${1:-}" in
_shard)
    shift
    n=$1 dir=$2 bin=$3
    shift 3
    k=${SLURM_ARRAY_TASK_ID:?_shard runs as a Slurm array task}
    exec "$bin" sweep "$@" --shard "$((SLURM_ARRAY_TASK_ID))/$n" --out "$dir/shard-$k.json"
    ;;
_merge)
    shift
    n=$1 dir=$2 bin=$3
    files=()
    for ((k = 1; k <= n; k++)); do
        files+=("$dir/shard-$k.json")
    done
    "$bin" sweep --merge "${files[@]}" --json "$dir/sweep.json" >"$dir/table.txt.tmp"
    mv "$dir/table.txt.tmp" "$dir/table.txt"
    cat "$dir/table.txt"
    exit 0
    ;;
esac

# On the login node: check the options, then submit.
n='' dir='' bin=snn-nav dry_run=false
extra=()
while (($#)); do
    case "$1" in
    -n) n=${2:?-n needs a count}; shift 2 ;;
    -o) dir=${2:?-o needs a directory}; shift 2 ;;
    -b) bin=${2:?-b needs a path}; shift 2 ;;
    -s) read -r -a extra <<<"${2:?-s needs sbatch options}"; shift 2 ;;
    --dry-run) dry_run=true; shift ;;
    -h | --help) usage; exit 0 ;;
    --) shift; break ;;
    *) usage >&2; die "unknown option $1 (the sweep's own options go after --)" ;;
    esac
done
[[ $n =~ ^[1-9][0-9]*$ ]] || { usage >&2; die "-n SHARDS must be a whole number >= 1, got '${n}'"; }
[[ -n $dir ]] || { usage >&2; die "-o DIR is required"; }
for a in "$@"; do
    case "$a" in
    --shard | --shard=* | --out | --out=* | --json | --json=* | --merge | --merge=*)
        die "$a is the script's to give; leave it out of SWEEP-OPTIONS" ;;
    esac
done
if [[ $bin == */* ]]; then
    [[ -x $bin ]] || die "-b $bin: not an executable file"
    bin=$(realpath -- "$bin")
else
    resolved=$(command -v "$bin") || die "$bin is not on PATH (give its path with -b)"
    bin=$resolved
fi
self=$(realpath -- "${BASH_SOURCE[0]}")

submit() {
    if $dry_run; then
        printf '%q ' sbatch "$@" >&2
        echo >&2
        echo DRY_RUN_JOB_ID
    else
        sbatch "$@"
    fi
}

dir=$(realpath -m -- "$dir")
if ! $dry_run; then
    command -v sbatch >/dev/null || die "sbatch not found: run this on a Slurm login node (or try --dry-run)"
    mkdir -p "$dir"
fi

array=$(submit --parsable --array="1-$n" --output="$dir/shard-%a.log" "${extra[@]}" \
    "$self" _shard "$n" "$dir" "$bin" "$@")
array=${array%%;*} # --parsable prints ID or ID;CLUSTER
merge=$(submit --parsable --dependency="afterok:$array" --job-name=snn-nav-sweep-merge \
    --output="$dir/merge.log" "${extra[@]}" --cpus-per-task=1 \
    "$self" _merge "$n" "$dir" "$bin")
merge=${merge%%;*}
if $dry_run; then
    echo "dry run: nothing submitted (the sbatch commands are above)"
else
    echo "submitted: array job $array ($n shards), merge job $merge after it; results in $dir/table.txt and $dir/sweep.json"
fi

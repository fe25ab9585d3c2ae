#!/usr/bin/env bash
# The real thing on this machine: a one-node Slurm cluster (Debian's slurm-wlm and munge,
# installed if missing), a quick study submitted as a 3-task job array through submit.sh, merged
# by the dependent job, and compared with the same study run in one process; then a shard killed
# mid-way (scancel of one array task), resumed by resubmitting that task only, and merged again.
# It stops the daemons it started (by their pid) and leaves nothing running. Run as root from the
# repository root after `cargo build --release --locked -p vfbench`.
set -euo pipefail
cd "$(dirname "$0")/../.."
vfbench=./target/release/vfbench
[ -x "$vfbench" ] || { echo "build first: cargo build --release --locked -p vfbench" >&2; exit 1; }
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi
tmp=$(mktemp -d /tmp/vfbench-slurm.XXXXXX)
pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  rm -rf "$tmp"
}
trap stop EXIT
log() { echo "[slurm test $(date +%T)] $*"; }

# munge: the key comes with the package (else create it); started unless one already runs.
chmod 755 "$tmp"
[ -f /etc/munge/munge.key ] || mungekey --create
if ! { [ -s /run/munge/munged.pid ] && kill -0 "$(cat /run/munge/munged.pid)" 2>/dev/null; }; then
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  su -s /bin/sh munge -c /usr/sbin/munged
  for _ in $(seq 50); do [ -s /run/munge/munged.pid ] && break; sleep 0.1; done
  pids+=("$(cat /run/munge/munged.pid)")
fi

host=$(hostname)
mkdir -p "$tmp/state" "$tmp/spool"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=vfbench-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
SlurmctldPort=26817
SlurmdPort=26818
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES State=UP MaxTime=INFINITE
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$tmp/slurmctld.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$tmp/slurmctld.pid")")
slurmd -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$tmp/slurmd.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$tmp/slurmd.pid")")
for _ in $(seq 100); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %T | grep -q idle || { cat "$tmp/slurmctld.log" "$tmp/slurmd.log" >&2; echo "the node did not come up" >&2; exit 1; }
log "one-node cluster up ($host, $(nproc) CPUs)"

wait_jobs() { # waits until none of the given jobs is pending or running
  for _ in $(seq 3000); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.5
  done
  echo "jobs $1 did not finish" >&2; squeue >&2; return 1
}
strip_wall() { # trials.csv without its wall-clock columns (wall_time_s, the stage costs in µs, and
  # the loop's waits for the camera threads, which a one-worker shard runs and a two-worker study
  # does not: trial/src/camera_pipeline.rs), and the run that made each record (its start differs)
  python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
keep = [i for i, c in enumerate(rows[0]) if "wall" not in c and not c.endswith("_us") and "camera_wait" not in c and "made_by" not in c]
w = csv.writer(sys.stdout, lineterminator="\n")
for r in rows:
    w.writerow([r[i] for i in keep])
PY
}
same_study() { # $1 $2: byte-identical trials.csv (wall-time columns aside) and report numbers
  cmp <(strip_wall "$1/trials.csv") <(strip_wall "$2/trials.csv")
  cmp "$1/report.json" "$2/report.json"
  "$vfbench" compare "$1" "$2" >/dev/null
}

log "submitting a quick study as 3 shards"
started=$(date +%s)
out=$(bash scripts/slurm/submit.sh --shards 3 --cpus 1 --out "$tmp/run" --quick)
echo "$out"
array=$(echo "$out" | sed -E 's/^array job ([0-9]+).*/\1/')
merge=$(echo "$out" | sed -E 's/.*merge job ([0-9]+).*/\1/')
wait_jobs "$array,$merge"
[ -f "$tmp/run/report.md" ] || { cat vfbench-*-"$merge".out vfbench-shard-"$array"_*.out >&2 || true; echo "the merge job wrote no report" >&2; exit 1; }
log "array and merge done in $(( $(date +%s) - started )) s"
rm -f vfbench-shard-"$array"_*.out vfbench-merge-"$merge".out

log "the same study in one process"
"$vfbench" study --quick --threads 2 --out "$tmp/single" >/dev/null
same_study "$tmp/single" "$tmp/run"
log "merged Slurm run = single-process run (trials.csv without wall times, report.json)"

log "a shard killed mid-way and resumed by resubmitting that task only"
out=$(bash scripts/slurm/submit.sh --shards 3 --cpus 1 --out "$tmp/run2" --quick)
array=$(echo "$out" | sed -E 's/^array job ([0-9]+).*/\1/')
merge=$(echo "$out" | sed -E 's/.*merge job ([0-9]+).*/\1/')
for _ in $(seq 600); do
  [ -s "$tmp/run2/shards/2/trials.jsonl" ] && break
  sleep 0.5
done
scancel "${array}_2"
scancel "$merge"
wait_jobs "$array,$merge"
done_before=$(wc -l < "$tmp/run2/shards/2/trials.jsonl")
planned=$(python3 -c "import json,sys; m=json.load(open(sys.argv[1])); print(sum(1 for i in range(len(m['plan'])) if i % 3 == 1))" "$tmp/run2/shards/2/study.json")
log "shard 2/3 cancelled with $done_before of its $planned trials"
if "$vfbench" merge --out "$tmp/run2-early" "$tmp/run2"/shards/* 2>"$tmp/early.err"; then
  [ "$done_before" -eq "$planned" ] || { echo "a merge with a cancelled shard succeeded" >&2; exit 1; }
else
  grep -q "trials missing" "$tmp/early.err"
  log "merge before the resume refused: $(grep -o '[0-9]* trials missing' "$tmp/early.err")"
fi
again=$(sbatch --parsable --array=2 --cpus-per-task=1 scripts/slurm/study.sbatch "$tmp/run2" 3 --quick)
merge=$(sbatch --parsable --dependency="afterok:$again" scripts/slurm/merge.sbatch "$tmp/run2")
wait_jobs "$again,$merge"
[ -f "$tmp/run2/report.md" ] || { echo "the merge after the resume wrote no report" >&2; exit 1; }
same_study "$tmp/single" "$tmp/run2"
grep -q "resuming, $done_before of" vfbench-shard-"$again"_2.out || [ "$done_before" -eq 0 ]
rm -f vfbench-shard-"${array}"_*.out vfbench-shard-"$again"_2.out vfbench-merge-"$merge".out
log "resumed shard merged: nothing lost or duplicated, same numbers as the single-process run"

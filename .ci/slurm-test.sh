#!/bin/bash
# Real single-node Slurm test of the study runner (REFERENCE §4): installs slurm-wlm + munge,
# starts munged, slurmctld and slurmd without systemd, submits a 3-task array of shards and a
# dependent merge job, and checks that the merged files are byte-identical to a local run.
# Needs root. Usage: .ci/slurm-test.sh   (STUDIES_BIN=path/to/studies to skip the build)
set -euo pipefail
REPO="$(cd "$(dirname "$0")/.." && pwd)"
cd "$REPO"
[ "$(id -u)" = 0 ] || { echo "slurm-test: needs root" >&2; exit 1; }

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi
if [ -z "${STUDIES_BIN:-}" ]; then
  cargo build -q --bin studies
  STUDIES_BIN="${CARGO_TARGET_DIR:-$REPO/target}/debug/studies"
fi
STUDIES_BIN="$(realpath "$STUDIES_BIN")"

W="$(mktemp -d /tmp/rmct-slurm.XXXXXX)"
chmod 755 "$W"
HOST="$(hostname -s)"
NODE_CPUS="$(nproc)"
MUNGE_PID=""
cleanup() {
  set +e
  [ -n "${SLURM_CONF:-}" ] && scontrol shutdown >/dev/null 2>&1
  sleep 1
  for p in "${CTLD_PID:-}" "${SLURMD_PID:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null; done
  if [ -f /run/munge/munged.pid ]; then kill "$(cat /run/munge/munged.pid)" 2>/dev/null; fi
  [ -n "${KEEP:-}" ] || rm -rf "$W"
}
trap cleanup EXIT

# --- munge (as the munge user, foreground process in the background) ---
mkdir -p /run/munge /var/log/munge /var/lib/munge
chown munge:munge /run/munge /var/log/munge /var/lib/munge /etc/munge
[ -s /etc/munge/munge.key ] || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
chown munge:munge /etc/munge/munge.key; chmod 400 /etc/munge/munge.key
if ! munge -n >/dev/null 2>&1; then
  runuser -u munge -- munged -F >"$W/munged.log" 2>&1 &
  for _ in $(seq 50); do munge -n >/dev/null 2>&1 && break; sleep 0.1; done
fi
munge -n | unmunge >/dev/null

# --- slurm.conf: one node, no accounting, no cgroups ---
mkdir -p "$W/state" "$W/spool"
cat >"$W/slurm.conf" <<CONF
ClusterName=rmct-ci
SlurmctldHost=$HOST
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/slurmctld.log
SlurmdLogFile=$W/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
NodeName=$HOST CPUs=$NODE_CPUS State=UNKNOWN
PartitionName=ci Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$W/slurm.conf"
slurmctld -D >"$W/slurmctld.out" 2>&1 & CTLD_PID=$!
slurmd -D >"$W/slurmd.out" 2>&1 & SLURMD_PID=$!
for i in $(seq 100); do
  if sinfo -h -o %T 2>/dev/null | grep -q idle; then break; fi
  [ "$i" = 100 ] && { echo "slurm-test: node never became idle" >&2; cat "$W"/slurm*.log >&2; exit 1; }
  sleep 0.3
done
echo "slurm-test: node $HOST idle"

# --- the study: the FEM-fit demo (works with every build) ---
cp studies/fem_fit_demo.toml "$W/study.toml"
sed -i "s|^base_design = .*|base_design = \"$REPO/geometry/chocron2014.toml\"|" "$W/study.toml"
export STUDIES="$STUDIES_BIN" STUDY="$W/study.toml" OUT="$W/out"
cd "$W"
ARRAY=$(sbatch --parsable --array=1-3 --export=ALL "$REPO/.ci/slurm/shards.sbatch")
MERGE=$(sbatch --parsable --dependency=afterok:"$ARRAY" --export=ALL "$REPO/.ci/slurm/merge.sbatch")
echo "slurm-test: array job $ARRAY, merge job $MERGE"
for i in $(seq 400); do
  STATE=$(scontrol show job "$MERGE" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1)
  case "$STATE" in
    COMPLETED) break ;;
    FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY) echo "slurm-test: merge job $STATE" >&2; cat "$W"/slurm-*.out >&2; exit 1 ;;
  esac
  [ "$i" = 400 ] && { echo "slurm-test: timeout (merge job $STATE)" >&2; squeue >&2; cat "$W"/slurm-*.out >&2; exit 1; }
  sleep 0.3
done
ls -d "$OUT"/shard-*-of-3 | wc -l | grep -qx 3

# --- local reference run, compare every file ---
"$STUDIES_BIN" run "$STUDY" --out "$W/local" --quiet
diff -r "$W/local" "$OUT/merged"
echo "slurm-test: OK — 3 shards on Slurm + dependent merge are byte-identical to the local run ($(($(wc -l <"$W/local/results.csv") - 1)) rows)"

#!/usr/bin/env bash
# The cluster path of the push sweep, tested on a single-node Slurm started here on localhost:
#   scripts/slurm/test-local-slurm.sh <pat-sim> [work folder]
# Starts munged, slurmctld and slurmd by hand (no systemd) with a generated slurm.conf and munge key in a private
# folder, submits a small sweep as a 3-shard job array plus the merge job (submit-push-sweep.sh --wait), runs the
# same sweep on this machine, and requires the merged sweep.csv to equal the one-machine sweep.csv byte for byte.
# Stops everything it started (trap) and leaves nothing running. Installs the Debian packages slurmctld, slurmd,
# slurm-client and munge when missing (as root); exit code 77 (ctest: skipped) with a message when they cannot be
# installed, 0 on success, 1 on a failure.
set -euo pipefail
pat_sim="$(realpath "${1:?usage: test-local-slurm.sh <pat-sim> [work folder]}")"
here="$(cd "$(dirname "$0")" && pwd)"
keep_work=1
if [ -z "${2:-}" ]; then keep_work=0; fi
work="$(realpath -m "${2:-$(mktemp -d /tmp/rmpwbc-slurm-test.XXXXXX)}")"

need=(slurmctld slurmd slurm-client munge)
missing=()
for p in "${need[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ] || ! DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
       "${missing[@]}" > "$work.apt.log" 2>&1; then
    echo "SKIPPED: Slurm packages (${missing[*]}) are not installed and cannot be installed here" \
         "(needs root and apt; log: $work.apt.log)"
    exit 77
  fi
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIPPED: a private Slurm with SlurmUser=root needs root"
  exit 77
fi

rm -rf "$work"
mkdir -p "$work"/{munge,state,spool,log,sweep}
chmod 755 "$work/munge"
pids=()
cleanup() {
  local rc=$?
  # Our own daemons only, by the process ids we started, then wait for them.
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ $rc -ne 0 ] && [ $rc -ne 77 ]; then
    echo "--- logs ($work/log) ---"
    tail -n 20 "$work"/log/*.log 2>/dev/null || true
  elif [ $keep_work -eq 0 ]; then
    rm -rf "$work"
  fi
  exit $rc
}
trap cleanup EXIT

# munge: its own key and socket, so a system munged (if any) is not touched.
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge/munge.key"
munged --foreground --force --socket="$work/munge/munge.socket" --key-file="$work/munge/munge.key" \
       --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munge.seed" \
       --log-file="$work/log/munged.log" > "$work/log/munged.out" 2>&1 &
pids+=($!)

host="$(hostname -s)"
port=$((20000 + RANDOM % 20000))
cat > "$work/slurm.conf" <<EOF
ClusterName=rmpwbc-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MailProg=/bin/true
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=batch_sched_delay=0
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
for _ in $(seq 50); do [ -S "$work/munge/munge.socket" ] && break; sleep 0.1; done
slurmctld -D -c -f "$SLURM_CONF" > "$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$work/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 0.2
done
sinfo -h -o "%P %T %c" || { echo "FAILED: slurmctld did not answer"; exit 1; }
# A node that never comes up would leave the jobs pending until the test's timeout: say why instead (slurmd's own
# words, e.g. "No filesystem mounted on /sys/fs/cgroup" in a chroot without the cgroup mount).
sinfo -h -o %T 2>/dev/null | grep -q idle ||
  { echo "FAILED: the node did not come up within 20 s; slurmd said:"; tail -n 5 "$work/log/slurmd.out"; exit 1; }

# A small sweep: 2 forces x 2 directions x 2 instants x 2 strategies = 16 trials in 4 lead-in groups.
grid=(--forces 40:110:70 --directions 0:90:90 --instants T2,T3)
start=$(date +%s%N)
"$here/submit-push-sweep.sh" --wait "$pat_sim" "$work/sweep" 3 "${grid[@]}"
end=$(date +%s%N)
echo "Slurm: 3 array tasks + merge in $(( (end - start) / 1000000 )) ms"
left=$(squeue -h 2>/dev/null | wc -l)
[ "$left" -eq 0 ] || { echo "FAILED: jobs left in the queue"; squeue; exit 1; }
"$pat_sim" sweep "${grid[@]}" --threads 2 --out "$work/local" > "$work/local.out" 2>&1
if cmp "$work/sweep/merged/sweep.csv" "$work/local/sweep.csv"; then
  echo "PASSED: the merged Slurm sweep.csv equals the one-machine sweep.csv ($(($(wc -l < "$work/local/sweep.csv") - 1)) trials)"
else
  echo "FAILED: merged and one-machine sweep.csv differ"
  exit 1
fi

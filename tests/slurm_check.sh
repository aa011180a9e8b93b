#!/usr/bin/env bash
# `cdhm sweep --engine slurm` on a one-node Slurm cluster of Debian's packages (slurm-wlm, munge;
# scripts/setup.sh installs them), started here in a directory of its own: munged, slurmctld and
# slurmd on this machine, on ports of their own, no cgroups, no accounting. A 16-run sweep through
# sbatch gives the local engine's results.csv byte for byte; a task planted as failed is listed by
# --status and --resubmit runs it again. The daemons are stopped afterwards, whatever happened.
# Fails with the reason when the cluster does not start.
#   tests/slurm_check.sh CDHM_BINARY
set -euo pipefail
cdhm=$1
fail() { echo "slurm_check: FAIL: $*" >&2; exit 1; }
for p in munged munge slurmctld slurmd sbatch squeue sinfo; do
  command -v "$p" >/dev/null || fail "$p is not installed (scripts/setup.sh installs slurm-wlm and munge)"
done

d=$(mktemp -d /tmp/cdhm-slurm.XXXXXX)
stop() {
  for f in slurmd slurmctld munged; do
    [ -f "$d/$f.pid" ] && kill "$(cat "$d/$f.pid")" 2>/dev/null || true
  done
  for _ in $(seq 50); do
    alive=0
    for f in slurmd slurmctld munged; do
      [ -f "$d/$f.pid" ] && kill -0 "$(cat "$d/$f.pid")" 2>/dev/null && alive=1
    done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  rm -rf "$d"
}
trap stop EXIT
logs() { for f in "$d"/*.log; do echo "--- $f"; tail -n 15 "$f"; done >&2; }

# Two free ports (nothing answers on them).
port() {
  local p
  for _ in $(seq 100); do
    p=$((20000 + RANDOM % 20000))
    (echo >"/dev/tcp/127.0.0.1/$p") 2>/dev/null || { echo "$p"; return; }
  done
  fail "no free port"
}
ctl_port=$(port)
node_port=$(port)
[ "$ctl_port" != "$node_port" ] || node_port=$((ctl_port + 1))
user=$(id -un)
host=$(hostname -s)

mkdir -p "$d/state" "$d/spool"
head -c 1024 /dev/urandom >"$d/munge.key"
chmod 400 "$d/munge.key"
munged --force --socket="$d/munge.socket" --key-file="$d/munge.key" --log-file="$d/munged.log" \
       --pid-file="$d/munged.pid" --seed-file="$d/munged.seed" || { logs; fail "munged did not start"; }
cat >"$d/slurm.conf" <<EOF
ClusterName=cdhmtest
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$ctl_port
SlurmdPort=$node_port
AuthType=auth/munge
AuthInfo=socket=$d/munge.socket
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
NodeName=$host CPUs=$(nproc) RealMemory=2000 State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$d/slurm.conf
slurmctld -f "$SLURM_CONF" || { logs; fail "slurmctld did not start"; }
slurmd -f "$SLURM_CONF" || { logs; fail "slurmd did not start"; }
for i in $(seq 100); do
  [ "$(sinfo -h -o %t 2>/dev/null)" = idle ] && break
  [ "$i" = 100 ] && { logs; fail "the node did not become idle within 20 s: $(sinfo 2>&1)"; }
  sleep 0.2
done

# The sweep: a short step, two gains on the grid, the cables' stiffness and the seed sampled.
cat >"$d/step.json" <<'EOF'
{"name": "short-step", "duration_s": 1.0, "targets": [{"t_s": 0.2, "joint": 1, "alpha_deg": 5}]}
EOF
cat >"$d/sweep.json" <<'EOF'
{"format": "cdhm-sweep", "version": 1, "name": "slurm-check", "experiment": "step.json",
 "grid": {"controller.k_theta_per_s": [2, 4]},
 "sample": {"runs": 8, "seed": 9, "vary": {"arm.cables.ea_N": {"uniform": [36000, 54000]},
                                          "sim.seed": {"integers": [1, 1000]}}}}
EOF
"$cdhm" sweep "$d/sweep.json" --out "$d/local" --jobs 2 || fail "the local engine failed"
"$cdhm" sweep "$d/sweep.json" --out "$d/cluster" --engine slurm --runs-per-task 4 2>"$d/submit.txt" ||
  { cat "$d/submit.txt" >&2; logs; fail "the submission failed"; }
grep -q "submitted job .*: 4 tasks of up to 4 runs (15 in all)" "$d/submit.txt" || { cat "$d/submit.txt" >&2; fail "unexpected submission"; }

wait_done() {
  for i in $(seq 600); do
    [ -z "$(squeue -h -o %i)" ] && return
    [ "$i" = 600 ] && { squeue >&2; logs; fail "the job array did not finish within 300 s"; }
    sleep 0.5
  done
}
wait_done
"$cdhm" sweep --status "$d/cluster" >"$d/status.txt" || { cat "$d/status.txt" >&2; logs; fail "--status says a task failed"; }
grep -q "4 done, 0 failed; 16 of 16 runs finished" "$d/status.txt" || { cat "$d/status.txt" >&2; fail "unexpected status"; }
"$cdhm" sweep --collect "$d/cluster" || fail "--collect failed"
cmp "$d/local/results.csv" "$d/cluster/results.csv" || fail "the cluster's results.csv differs from the local engine's"

# A failed task (planted: task 2's runs removed and its exit status 1): listed, resubmitted alone,
# the same results again.
sed -n 3p "$d/cluster/slurm/tasks-0.txt" >"$d/task2.txt"
IFS=- read -r a b <"$d/task2.txt"
for r in $(seq "$a" "$b"); do rm -rf "$d/cluster/runs/$r"; done
echo 1 >"$d/cluster/slurm/task-0-2.exit"
if "$cdhm" sweep --status "$d/cluster" >"$d/status.txt"; then fail "--status did not see the failed task"; fi
grep -q "task 2: exit 1, log " "$d/status.txt" || { cat "$d/status.txt" >&2; fail "the failed task is not listed"; }
"$cdhm" sweep --resubmit "$d/cluster" 2>"$d/resubmit.txt" || { cat "$d/resubmit.txt" >&2; fail "--resubmit failed"; }
grep -q "resubmitted tasks 2 of job" "$d/resubmit.txt" || { cat "$d/resubmit.txt" >&2; fail "unexpected resubmission"; }
wait_done
"$cdhm" sweep --status "$d/cluster" >"$d/status.txt" || { cat "$d/status.txt" >&2; fail "the resubmitted task failed"; }
"$cdhm" sweep --collect "$d/cluster" || fail "--collect failed after the resubmission"
cmp "$d/local/results.csv" "$d/cluster/results.csv" || fail "after the resubmission, results.csv differs"
echo "slurm_check: 16 runs through sbatch on a one-node cluster ($host, $(nproc) CPUs): results.csv as the local engine's; a failed task resubmitted alone"

#!/usr/bin/env bash
# A one-machine Slurm cluster for trying and testing the render farm (issue 8): its own munged, slurmctld and slurmd,
# configured from a slurm.conf generated in a state folder, talking over loopback on ports of their own.
# Nothing in /etc/slurm or /etc/munge is read or changed, and a system munged or slurm (if any) is left alone.
# Usage: scripts/slurm-local.sh start|stop|status|logs [STATE_DIR] [LINES]  (default STATE_DIR: ${TMPDIR:-/tmp}/weft-slurm)
#   start   generates munge.key and slurm.conf in STATE_DIR, starts the three daemons, waits until the node is idle,
#           prints `export SLURM_CONF=...` and writes STATE_DIR/env.sh to source; exits 0 if already running
#   stop    stops exactly the daemons that start started (by their pid files, checked against /proc), waits for
#           them to exit; safe to run twice
#   status  says whether the daemons run, and shows sinfo
#   logs    prints the last LINES (default 100) lines of the daemons' logs and of jobcomp.log (what a failed test
#           shows; they stay after stop, until the next start)
# Environment: WEFT_SLURM_PORT first port tried (default 6917; controller and node take two free ports from it),
#   WEFT_SLURM_MEM_MB memory the node offers to jobs (default: 3/4 of MemTotal), WEFT_SLURM_CPUS (default: nproc).
# Needs root (the daemons run as root, SlurmUser=root) and Debian's slurmctld, slurmd, slurm-client and munge.
set -euo pipefail

cmd=${1:-}
dir=${2:-${TMPDIR:-/tmp}/weft-slurm}
dir=$(realpath -m "$dir") # the daemons chdir away: every path in the conf and on their command lines is absolute
node=weft-local # a fixed node name given to slurmd with -N, so the host's name does not matter
daemons=(munged slurmctld slurmd)

die() { echo "slurm-local: $*" >&2; exit 1; }

# The pid in DIR/NAME.pid when that process is alive and still is NAME (a recycled pid is not ours); empty otherwise.
live_pid() {
  local name=$1 pid exe
  [ -f "$dir/$name.pid" ] || return 0
  pid=$(tr -dc '0-9' <"$dir/$name.pid")
  [ -n "$pid" ] && [ -r "/proc/$pid/cmdline" ] || return 0
  exe=$(tr '\0' '\n' <"/proc/$pid/cmdline" | head -n 1)
  # Ours were started with this folder's key, socket or conf on their command line.
  if [ "$(basename "$exe")" = "$name" ] && tr '\0' '\n' <"/proc/$pid/cmdline" | grep -qxF -e "$dir/slurm.conf" \
       -e "--socket=$dir/munge.socket"; then
    echo "$pid"
  fi
}

# Only /proc is read for processes and ports (procps and iproute2 are not on every Debian machine).

# Our job steps: slurmstepd processes with this cluster's SLURM_CONF in their environment (start gives it to slurmd,
# whose steps inherit it).
our_stepds() {
  local p
  for p in /proc/[0-9]*; do
    [ "$(cat "$p/comm" 2>/dev/null)" = slurmstepd ] || continue
    { tr '\0' '\n' <"$p/environ"; } 2>/dev/null | grep -qxF "SLURM_CONF=$dir/slurm.conf" && echo "${p#/proc/}"
  done
  return 0
}

# The given pids and all their descendants, by the parent pids in /proc/PID/stat (field 4, after the "(comm)").
tree() {
  local -A parent_of=()
  local p stat pid todo=("$@")
  for p in /proc/[0-9]*; do
    stat=$(cat "$p/stat" 2>/dev/null) || continue
    stat=${stat##*) }
    parent_of[${p#/proc/}]=$(cut -d' ' -f2 <<<"$stat")
  done
  while [ ${#todo[@]} -gt 0 ]; do
    pid=${todo[0]}; todo=("${todo[@]:1}")
    echo "$pid"
    for p in "${!parent_of[@]}"; do [ "${parent_of[$p]}" != "$pid" ] || todo+=("$p"); done
  done
}

zombie() { [ "$({ awk '{print $3}' "/proc/$1/stat"; } 2>/dev/null)" = Z ]; }

stop_all() {
  local name pid i entry ids=() pids=() stray=() left
  # Jobs first, through the controller, so that their processes get SIGTERM then SIGKILL (KillWait) as on a real
  # cluster, instead of being orphaned when slurmd goes.
  if [ -n "$(live_pid slurmctld)" ]; then
    # Ids like 12_[0-3] are read into an array, never split and globbed.
    mapfile -t ids < <(SLURM_CONF=$dir/slurm.conf squeue -h -o %i 2>/dev/null || true)
    if [ ${#ids[@]} -gt 0 ]; then
      echo "slurm-local: cancelling jobs ${ids[*]}"
      SLURM_CONF=$dir/slurm.conf scancel "${ids[@]}" 2>/dev/null || true
      for ((i = 0; i < 150; i++)); do # 15 s: KillWait (5 s) and the epilogue
        [ -n "$(our_stepds)" ] || break
        sleep 0.1
      done
    fi
  fi
  # Node first, controller next, munge last: each one still has what it talks to while it shuts down.
  for name in slurmd slurmctld munged; do
    pid=$(live_pid "$name")
    if [ -n "$pid" ]; then
      kill -TERM "$pid" 2>/dev/null || true
      pids+=("$name:$pid")
    fi
  done
  for entry in ${pids[@]+"${pids[@]}"}; do
    name=${entry%%:*}; pid=${entry#*:}
    for ((i = 0; i < 100; i++)); do # 10 s, then SIGKILL
      [ -e "/proc/$pid" ] || break
      zombie "$pid" && break
      sleep 0.1
    done
    if [ -e "/proc/$pid" ] && ! zombie "$pid"; then
      echo "slurm-local: $name ($pid) did not stop on SIGTERM; killing it" >&2
      kill -KILL "$pid" 2>/dev/null || true
    fi
    echo "slurm-local: stopped $name ($pid)"
  done
  # A step that outlived all that (the controller was already gone, say): end it and the job's processes under it.
  left=$(our_stepds)
  if [ -n "$left" ]; then
    # shellcheck disable=SC2086
    mapfile -t stray < <(tree $left)
    echo "slurm-local: killing leftover job steps and their processes: ${stray[*]}" >&2
    kill -KILL "${stray[@]}" 2>/dev/null || true
  fi
  # The daemons forked away from us, so PID 1 reaps them; give it a few seconds, so that ps right after stop shows
  # no <defunct> entries either (they are harmless).
  for entry in ${pids[@]+"${pids[@]}"}; do
    pid=${entry#*:}
    for ((i = 0; i < 50; i++)); do [ -e "/proc/$pid" ] || break; sleep 0.1; done
  done
  for name in "${daemons[@]}"; do rm -f "$dir/$name.pid"; done
  rm -f "$dir/env.sh" # it would point at a stopped cluster
}

# The last $1 (default 20) lines of each daemon's log and of the finished-jobs file, on stderr.
log_tails() {
  local f lines=${1:-20}
  for f in munged.log slurmctld.log slurmd.log jobcomp.log; do
    [ -f "$dir/$f" ] || continue
    echo "---- $dir/$f (last $lines lines)" >&2
    tail -n "$lines" "$dir/$f" >&2
  done
}

# Two consecutive free TCP ports from $1 on: not listening in /proc/net/tcp or tcp6 (state 0A, port in hex).
free_ports() {
  local p=$1 used="" hex
  while read -r hex; do
    used+="$((16#$hex))"$'\n'
  done < <(awk '$4 == "0A" {split($2, a, ":"); print a[2]}' /proc/net/tcp /proc/net/tcp6 2>/dev/null)
  for ((; p < $1 + 200; p += 2)); do
    if ! grep -qxF -e "$p" -e "$((p + 1))" <<<"$used"; then echo "$p $((p + 1))"; return; fi
  done
  die "no two free ports in $1..$(($1 + 200))"
}

write_conf() {
  local ctl_port=$1 node_port=$2 cpus mem_mb
  cpus=${WEFT_SLURM_CPUS:-$(nproc)}
  mem_mb=${WEFT_SLURM_MEM_MB:-$(awk '/^MemTotal:/ {printf "%d", $2 / 1024 * 3 / 4}' /proc/meminfo)}
  cat >"$dir/slurm.conf" <<EOF
# Generated by scripts/slurm-local.sh: a one-machine cluster on loopback. Regenerated by every start.
ClusterName=weft-local
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctl_port
SlurmdPort=$node_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# A container: no cgroups, no systemd. linuxproc follows a job's processes through their parents.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
# Finished jobs are written here (state, exit code); sacct needs accounting, which this cluster has not.
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.log
MpiDefault=none
MailProg=/bin/true
SwitchType=switch/none
# Cores and memory are consumed, so array tasks run side by side and --mem is honoured (jobs without it get
# DefMemPerCPU per CPU rather than the whole node).
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=256
ReturnToService=2
# Low latency for tests: schedule at once on submit and on completion, the main loop every 2 s.
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_interval=2,bf_interval=2,sched_min_interval=0
# A finished job stays known to scontrol/squeue -t all for MinJobAge s; a cancelled step gets SIGKILL KillWait s
# after SIGTERM.
MinJobAge=60
KillWait=5
InactiveLimit=0
SlurmdTimeout=60
SlurmctldTimeout=30
# A loaded machine (a build on every core, as in a test run) can take many seconds to fork a job step and answer
# an RPC: with the defaults (10 s each) a batch launch timed out, and the job ended "launch failed requeued held".
MessageTimeout=30
BatchStartTimeout=120
# Use the CPUs and memory below even where the hardware says otherwise (no drain for "low RealMemory").
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 NodeHostname=$node CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
# Refuse at submit what the node can never run (more CPUs or memory than it has) instead of pending forever.
EnforcePartLimits=ALL
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
}

wait_idle() {
  local i state
  for ((i = 0; i < 300; i++)); do # 30 s
    state=$(SLURM_CONF=$dir/slurm.conf sinfo -h -N -n "$node" -o %T 2>/dev/null || true)
    [ "$state" = idle ] && return 0
    for name in "${daemons[@]}"; do
      [ -n "$(live_pid "$name")" ] || { echo "slurm-local: $name exited" >&2; return 1; }
    done
    sleep 0.1
  done
  echo "slurm-local: node $node not idle after 30 s (sinfo: ${state:-nothing})" >&2
  return 1
}

start() {
  local name running=0 ctl_port node_port
  for name in "${daemons[@]}"; do [ -z "$(live_pid "$name")" ] || running=$((running + 1)); done
  if [ "$running" -eq 3 ]; then
    echo "slurm-local: already running in $dir"
    echo "export SLURM_CONF=$dir/slurm.conf"
    exit 0
  fi
  [ "$running" -eq 0 ] || { echo "slurm-local: partly running in $dir; stopping it first"; stop_all; }
  for name in munged mungekey slurmctld slurmd sinfo sbatch; do
    command -v "$name" >/dev/null || die "$name not found: apt-get install slurmctld slurmd slurm-client munge"
  done
  [ "$(id -u)" -eq 0 ] || die "needs root (the daemons run as root)"
  # A unix socket path holds at most 107 bytes.
  [ ${#dir} -le 90 ] || die "state folder path too long for munge's socket (over 90 characters): $dir"

  # A fresh cluster every start: no state, jobs or logs of an earlier one.
  mkdir -p "$dir"
  rm -rf "$dir/state" "$dir/spool" "$dir"/*.log "$dir"/munge.* "$dir/env.sh"
  mkdir -p "$dir/state" "$dir/spool"
  chmod 0755 "$dir" # munged refuses a socket folder that others can write, and warns on one they cannot enter

  mungekey --create --keyfile="$dir/munge.key" --force
  chmod 0600 "$dir/munge.key"
  # munged as root needs --force; its own socket, pid, log and seed files keep it apart from a system munged.
  munged --force --socket="$dir/munge.socket" --key-file="$dir/munge.key" --pid-file="$dir/munged.pid" \
         --log-file="$dir/munged.log" --seed-file="$dir/munge.seed" \
    || { log_tails; stop_all; die "munged did not start"; }

  # Two starts at once (parallel tests, each with its own folder) would pick the same free ports: from picking them
  # until the daemons listen, hold a machine-wide lock. It is released when this script exits.
  exec 9>"${TMPDIR:-/tmp}/weft-slurm-ports.lock"
  flock -w 60 9 || die "another slurm-local.sh start held the port lock for 60 s"
  read -r ctl_port node_port <<<"$(free_ports "${WEFT_SLURM_PORT:-6917}")"
  write_conf "$ctl_port" "$node_port"
  # Both daemonize (stdio to /dev/null) and write their pid files; neither may keep the lock's descriptor. slurmd
  # gets SLURM_CONF so that its job steps carry it, which is how stop knows them.
  slurmctld -f "$dir/slurm.conf" 9>&- || { log_tails; stop_all; die "slurmctld did not start"; }
  SLURM_CONF=$dir/slurm.conf slurmd -f "$dir/slurm.conf" -N "$node" 9>&- \
    || { log_tails; stop_all; die "slurmd did not start"; }

  if ! wait_idle; then
    log_tails; stop_all; die "start failed"
  fi
  exec 9>&-
  echo "export SLURM_CONF=$dir/slurm.conf" >"$dir/env.sh"
  echo "slurm-local: running in $dir (controller port $ctl_port, node port $node_port); for the client commands:"
  echo "export SLURM_CONF=$dir/slurm.conf"
}

status() {
  local name pid rc=0
  for name in "${daemons[@]}"; do
    pid=$(live_pid "$name")
    if [ -n "$pid" ]; then echo "slurm-local: $name running ($pid)"; else echo "slurm-local: $name not running"; rc=1; fi
  done
  [ "$rc" -ne 0 ] || SLURM_CONF=$dir/slurm.conf sinfo
  return "$rc"
}

case "$cmd" in
  start) start ;;
  stop) [ -d "$dir" ] && stop_all; echo "slurm-local: stopped ($dir)" ;;
  status) status ;;
  logs) log_tails "${3:-100}" 2>&1 ;;
  *) echo "usage: scripts/slurm-local.sh start|stop|status|logs [STATE_DIR] [LINES]" >&2; exit 2 ;;
esac

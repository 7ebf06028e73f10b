#!/usr/bin/env bash
# Suite rtsim-slurm: `rtsim sweep --slurm`, `--slurm-script` and `--collect`
# (sim/cli/rt_sweep.h) on a real Slurm cluster of one node started here:
# munged with its own key and socket, slurmctld and slurmd (Debian's
# slurm-wlm) from a slurm.conf in the scratch directory, on free local ports,
# no cgroups (proctrack/linuxproc, task/none). Nothing of /etc is read but
# what the packages install; every daemon started is stopped on exit (also
# on a failure or a signal).
# A 2 x 2 sweep through the cluster gives sweep.csv and sweep.json equal to
# the same sweep run locally with -j but for the host time, and per point
# the same command line, statistics and images; a sweep written with
# --slurm-script and not submitted is collected as missing, then submitted
# with sbatch by hand: its failing point is listed with its error; a rerun
# of a finished sweep submits nothing; bad flags are one line, exit 2.
set -u
cd "$(dirname "$0")/../.."
bin=$PWD/build/rtsim
suite=rtsim-slurm
. tests/sim/check_lib.sh
summary() {
  echo "rtsim-slurm: $checks checks, $failures failed -> $([ "$failures" = 0 ] && [ "$checks" -gt 0 ] && echo PASS || echo FAIL)"
  [ "$failures" = 0 ] && [ "$checks" -gt 0 ]
}
col() {   # col CSV POINT COLUMN: the value in the point's row
  awk -F, -v p="$2" -v c="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) n = i; next }
    $1 == p { print $n }' "$1"
}
# the results without the host's time (the only figures that differ between two runs)
nohost_csv() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "host_seconds") h = i }
  { $h = ""; print }' "$1"; }
nohost_json() { sed -E 's/"host_seconds": [^,]*,//' "$1"; }
nohost_stats() { grep -Ev '^sim\.(host_seconds|cycles_per_host_second|rays_per_host_second) ' "$1"; }

# bad command lines: one line, exit 2, nothing submitted
one=(--scene scenes/cornell.json --grid dram.latency=40 --res 16x16 --spp 1)
pt=("${one[@]}" --out "$tmp/bad")
refused "rtsim sweep: --partition needs --slurm or --slurm-script" "${pt[@]}" --partition rtsim
refused "rtsim sweep: --collect DIR takes no other option (--grid given)" --collect "$tmp" --grid dram.latency=40
refused "rtsim sweep: --collect $tmp/none: No such file or directory" --collect "$tmp/none"
refused "rtsim sweep: --collect $tmp: no sweep-spec.txt (not the directory of a sweep)" --collect "$tmp"
refused "rtsim sweep: --time 1h: expected minutes" "${pt[@]}" --slurm --time 1h
refused "rtsim sweep: --mem lots: expected a size" "${pt[@]}" --slurm --mem lots
refused "rtsim sweep: --partition a;b: expected partition names" "${pt[@]}" --slurm --partition 'a;b'
refused "rtsim sweep: --spec FILE --task I (a Slurm array task's command) go together" --spec "$tmp/x"
ok '[ ! -e $tmp/bad ]' "a refused sweep created its output directory"
# sbatch missing: one line, exit 1, the script kept
out=$(PATH=/nonexistent "$bin" sweep "${one[@]}" --out "$tmp/nosb" --slurm 2>&1 >/dev/null)
rc=$?
ok '[ "$rc" = 1 ] && [ "$(echo "$out" | wc -l)" = 1 ] &&
    echo "$out" | grep -qF "rtsim sweep: --slurm: cannot run sbatch: No such file or directory" &&
    echo "$out" | grep -qF "(the script is $tmp/nosb/sweep.sbatch)" && [ -s $tmp/nosb/sweep.sbatch ]' \
   "--slurm without sbatch: want one line and exit 1: rc $rc, $out"

# The cluster. Everything under $sl; SLURM_CONF names its slurm.conf for
# the clients (sbatch, squeue) and reaches the jobs through sbatch.
sl=$tmp/slurm
mkdir -p "$sl/state" "$sl/spool"
conf=$sl/slurm.conf
munge_pid= ctld_pid= slurmd_pid=
alive() { local p; for p; do kill -0 "$p" 2>/dev/null && return 0; done; return 1; }
stop() {   # stop PID...: SIGTERM, SIGKILL after 5 s
  local end=$((SECONDS + 5))
  kill "$@" 2>/dev/null
  while alive "$@" && [ $SECONDS -lt $end ]; do sleep 0.1; done
  kill -9 "$@" 2>/dev/null
  wait "$@" 2>/dev/null
}
cluster_jobs() {   # the processes of this cluster's jobs: their environment names its slurm.conf
  local p
  for p in /proc/[0-9]*; do
    p=${p#/proc/}
    [ "$p" != $$ ] && [ "$p" != "$ctld_pid" ] && [ "$p" != "$slurmd_pid" ] &&
      tr '\0' '\n' 2>/dev/null < "/proc/$p/environ" | grep -qxF "SLURM_CONF=$conf" && echo "$p"
  done
}
# the controller first (nothing more is scheduled), then the node, what is
# left of the jobs, and munged
stop_cluster() {
  if [ -n "$ctld_pid" ]; then
    timeout 5 scancel --quiet --state=PENDING,RUNNING --user=root > /dev/null 2>&1
    stop "$ctld_pid"
  fi
  [ -n "$slurmd_pid" ] && stop "$slurmd_pid"
  local left
  left=$(cluster_jobs)
  [ -n "$left" ] && stop $left
  [ -n "$munge_pid" ] && stop "$munge_pid"
  rm -rf "$tmp"
}
trap stop_cluster EXIT
trap 'fail "interrupted by a signal"; summary; exit 1' INT TERM
die() {   # die MESSAGE: one failure with the daemons' last log lines; the suite ends
  local f tails=""
  for f in munged slurmctld slurmd; do
    [ -s "$sl/$f.log" ] && tails="$tails; $f's log ends: $(tail -n 3 "$sl/$f.log" | tr '\n' '|')"
  done
  fail "$1$tails"
  summary
  exit 1
}
wait_for() {   # wait_for SECONDS COMMAND...: true as soon as COMMAND succeeds
  local end=$((SECONDS + $1)); shift
  until "$@" > /dev/null 2>&1; do
    [ $SECONDS -ge $end ] && return 1
    sleep 0.2
  done
}
for d in munged slurmctld slurmd sbatch squeue; do
  command -v $d > /dev/null || die "$d is not installed (make deps installs munge and slurm-wlm)"
done
[ "$(id -u)" = 0 ] || die "the test cluster's slurmd runs jobs as root: run the suite as root"
port_free() { ! (exec 3<> "/dev/tcp/127.0.0.1/$1") 2> /dev/null; }
port=$((20000 + ($$ * 13) % 30000))
until port_free $port && port_free $((port + 1)); do port=$((port + 2)); done
node=$(hostname -s)
mem_mb=$(awk '/^MemTotal/ { print int($2 / 1024 / 2) }' /proc/meminfo)

dd if=/dev/urandom of="$sl/munge.key" bs=1024 count=1 2> /dev/null
chmod 400 "$sl/munge.key"
munged --foreground --force --socket="$sl/munge.sock" --key-file="$sl/munge.key" --pid-file="$sl/munged.pid" \
  --seed-file="$sl/munged.seed" --log-file="$sl/munged.log" > "$sl/munged.log" 2>&1 &
munge_pid=$!
wait_for 10 bash -c "munge -n -S '$sl/munge.sock' | unmunge -S '$sl/munge.sock'" ||
  die "munged did not answer on $sl/munge.sock within 10 s"

: > "$sl/plugstack.conf"
cat > "$conf" <<EOF
ClusterName=rtsimtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$sl/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$sl/state
SlurmdSpoolDir=$sl/spool
SlurmctldPidFile=$sl/slurmctld.pid
SlurmdPidFile=$sl/slurmd.pid
PlugStackConfig=$sl/plugstack.conf
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/builtin
SchedulerParameters=sched_min_interval=0,batch_sched_delay=0
MpiDefault=none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$mem_mb State=UNKNOWN
PartitionName=rtsim Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$conf
slurmctld -D -f "$conf" > "$sl/slurmctld.log" 2>&1 &
ctld_pid=$!
wait_for 20 bash -c 'scontrol ping | grep -q UP' || die "slurmctld did not answer on port $port within 20 s"
slurmd -D -f "$conf" -N "$node" > "$sl/slurmd.log" 2>&1 &
slurmd_pid=$!
wait_for 20 bash -c "sinfo -h -n '$node' -o %T | grep -qx idle" ||
  die "node $node not idle within 20 s (sinfo: $(sinfo -h -o '%T %E' 2>&1))"

job_of() { sed -n 's/^rtsim sweep: submitted Slurm job \([0-9]*\):.*/\1/p' "$1"; }
wait_job() {   # wait_job ID: until the job has left the queue (60 s at most)
  wait_for 60 bash -c "[ -z \"\$(squeue -h -j $1 2>&1)\" ]" || die "Slurm job $1 still queued after 60 s: $(squeue -j "$1" 2>&1 | tail -n 2 | tr '\n' '|')"
}

# The same sweep locally and through the cluster.
sw=(--scene scenes/cornell.json --grid accel.traversal=full-stack,restart-trail --grid dram.latency=40,160
    --res 16x16 --spp 1 --engine rtl)
"$bin" sweep "${sw[@]}" --slurm --partition rtsim --time 5 --mem 200M --out "$tmp/cl" > "$tmp/s.out" 2>&1
rc=$?
job=$(job_of "$tmp/s.out")
ok '[ "$rc" = 0 ] && [ -n "$job" ] && grep -q "4 array tasks (0-3) of 4 points" $tmp/s.out' \
   "--slurm: want the job submitted: rc $rc, $(cat $tmp/s.out)"
script=$tmp/cl/sweep.sbatch
ok 'grep -qx "#SBATCH --array=0-3" $script && grep -qx "#SBATCH --partition=rtsim" $script &&
    grep -qx "#SBATCH --time=5" $script && grep -qx "#SBATCH --mem=200M" $script &&
    grep -qx "#SBATCH --output=$(realpath $tmp/cl)/slurm-task-%a.log" $script &&
    grep -qx "exec $bin sweep --spec $(realpath $tmp/cl)/sweep-spec.txt --task \"\$SLURM_ARRAY_TASK_ID\"" $script' \
   "sweep.sbatch: want the array, partition, time, memory, logs and the task command: $(grep -v '^#!' $script | tr '\n' '|')"
# while the cluster runs it: the local run, and a second sweep written,
# collected as missing and submitted
"$bin" sweep "${sw[@]}" -j 2 --out "$tmp/local" > "$tmp/l.out" 2>&1
rc=$?
ok '[ "$rc" = 0 ] && grep -q "4 points (4 run" $tmp/l.out' "local sweep: $(cat $tmp/l.out)"
# The second sweep, only written (--slurm-script): every point missing; submitted by
# hand, one point fails (the watchdog stops its launch) and is listed with its error.
fw=(--scene scenes/cornell.json --grid sim.max_cycles=0,50 --res 16x16 --spp 1 --engine rtl --out "$tmp/cf")
"$bin" sweep "${fw[@]}" --slurm-script "$tmp/f.sbatch" > "$tmp/w.out" 2>&1
rc=$?
ok '[ "$rc" = 0 ] && grep -q "wrote $tmp/f.sbatch, a Slurm job array of 2 tasks (0-1)" $tmp/w.out &&
    [ -z "$(squeue -h -o %F | grep -vx "$job")" ]' \
   "--slurm-script: want the script written and nothing submitted: $(cat $tmp/w.out)"
"$bin" sweep --collect "$tmp/cf" > "$tmp/m.out" 2> "$tmp/m.err"
rc=$?
ok '[ "$rc" = 1 ] && [ "$(grep -c . $tmp/m.err)" = 2 ] &&
    grep -qF "rtsim sweep: point cornell_sim.max_cycles=50 (task 1) missing: never ran (no $tmp/cf/cornell_sim.max_cycles=50/sweep-point.txt, no $tmp/cf/slurm-task-1.log)" $tmp/m.err &&
    grep -q "collected 2 points (0 done, 0 failed, 2 missing)" $tmp/m.out &&
    [ "$(col $tmp/cf/sweep.csv cornell_sim.max_cycles=0 exit)" = "" ] && grep -q "\"exit\": null, \"error\": \"never ran" $tmp/cf/sweep.json &&
    [ "$(grep -c "<td>missing</td>" $tmp/cf/sweep.html)" = 2 ]' \
   "--collect before the job: want 2 missing points, exit 1: rc $rc, $(cat $tmp/m.out $tmp/m.err)"
job2=$(sbatch --parsable "$tmp/f.sbatch" 2>&1)
[[ "$job2" =~ ^[0-9]+$ ]] || die "sbatch $tmp/f.sbatch: $job2"
[ -n "$job" ] || die "no job to wait for"
wait_job "$job"
for i in 0 1 2 3; do
  ok 'grep -q "^rtsim sweep: task $i of Slurm job $job: point cornell_.*: exit 0$" $tmp/cl/slurm-task-$i.log' \
     "task $i: want its Slurm log to name the job and the point: $(cat $tmp/cl/slurm-task-$i.log 2>&1 | head -3)"
done
"$bin" sweep --collect "$tmp/cl" > "$tmp/c.out" 2> "$tmp/c.err"
rc=$?
ok '[ "$rc" = 0 ] && [ ! -s $tmp/c.err ] && grep -q "collected 4 points (4 done, 0 failed, 0 missing)" $tmp/c.out' \
   "--collect: want 4 points done, exit 0: rc $rc, $(cat $tmp/c.out $tmp/c.err)"
ok '[ "$(grep -c ",0,[1-9][0-9]*," $tmp/cl/sweep.csv)" = 4 ] &&
    [ "$(nohost_csv $tmp/cl/sweep.csv)" = "$(nohost_csv $tmp/local/sweep.csv)" ]' \
   "sweep.csv from the cluster differs from the local one: $(diff <(nohost_csv $tmp/local/sweep.csv) <(nohost_csv $tmp/cl/sweep.csv) | head -4)"
ok '[ "$(nohost_json $tmp/cl/sweep.json)" = "$(nohost_json $tmp/local/sweep.json)" ] &&
    [ "$(grep -c "\"host_seconds\": " $tmp/cl/sweep.json)" = 4 ]' \
   "sweep.json from the cluster differs from the local one: $(diff <(nohost_json $tmp/local/sweep.json) <(nohost_json $tmp/cl/sweep.json) | head -4)"
ok '[ "$(grep -c "<svg" $tmp/cl/sweep.html)" = 14 ]' "collected sweep.html: want 14 plots"
for d in "$tmp"/local/cornell_*; do
  p=${d##*/}
  ok '[ "$(sed "s#$tmp/local#D#" $d/sweep-point.txt)" = "$(sed "s#$tmp/cl#D#" $tmp/cl/$p/sweep-point.txt)" ] &&
      [ "$(nohost_stats $d/stats.txt)" = "$(nohost_stats $tmp/cl/$p/stats.txt)" ] &&
      cmp -s $d/image.exr $tmp/cl/$p/image.exr && cmp -s $d/heatmaps.exr $tmp/cl/$p/heatmaps.exr' \
     "point $p: want the command line, stats.txt and images of the local run"
done
"$bin" sweep "${sw[@]}" --slurm --out "$tmp/cl" > "$tmp/r.out" 2>&1
rc=$?
ok '[ "$rc" = 0 ] && grep -q "all 4 points were done before, nothing for Slurm" $tmp/r.out' \
   "--slurm on a finished sweep: want nothing submitted: $(cat $tmp/r.out)"
# points whose records are gone are the only tasks of a new array, -j N its throttle
for p in full-stack_dram.latency=40 restart-trail_dram.latency=40 restart-trail_dram.latency=160; do
  rm "$tmp/cl/cornell_accel.traversal=$p/sweep-point.txt"   # points 0, 2 and 3
done
"$bin" sweep "${sw[@]}" -j 2 --slurm-script "$tmp/again.sbatch" --out "$tmp/cl" > "$tmp/a.out" 2>&1
rc=$?
ok '[ "$rc" = 0 ] && grep -q "a Slurm job array of 3 tasks (0,2-3%2) of 4 points" $tmp/a.out &&
    grep -qx "#SBATCH --array=0,2-3%2" $tmp/again.sbatch' \
   "--slurm-script after 3 records removed: want tasks 0,2-3 at most 2 at once: $(cat $tmp/a.out)"

wait_job "$job2"
"$bin" sweep --collect "$tmp/cf" > "$tmp/f.out" 2> "$tmp/f.err"
rc=$?
ok '[ "$rc" = 1 ] && [ "$(grep -c . $tmp/f.err)" = 1 ] &&
    grep -q "^rtsim sweep: point cornell_sim.max_cycles=50 failed (exit 3): rtsim: accelerator watchdog" $tmp/f.err &&
    grep -q "collected 2 points (1 done, 1 failed, 0 missing)" $tmp/f.out &&
    [ "$(col $tmp/cf/sweep.csv cornell_sim.max_cycles=0 exit)" = 0 ] && [ "$(col $tmp/cf/sweep.csv cornell_sim.max_cycles=50 exit)" = 3 ] &&
    grep -q "\"exit\": 3, \"error\": \"rtsim: accelerator watchdog" $tmp/cf/sweep.json' \
   "--collect with a failed point: want it listed with its error, exit 1: rc $rc, $(cat $tmp/f.out $tmp/f.err)"
ok 'grep -q "rtsim sweep: point cornell_sim.max_cycles=50 failed (exit 3)" $tmp/cf/slurm-task-1.log' \
   "the failing task's Slurm log: want its error: $(head -3 $tmp/cf/slurm-task-1.log 2>&1)"
refused "rtsim sweep: --task 7: expected a point's index, 0..1" --spec "$tmp/cf/sweep-spec.txt" --task 7

summary

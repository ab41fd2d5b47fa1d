#!/bin/bash
# Run by lfc-deploy-check.service inside the booted deploy root (tests/deploy/run.sh): systemd is
# PID 1, lfc's .deb is installed as a user would install it, nothing of the build host is mounted.
# Asserts what issue 20 item 5 names; prints "ok"/"FAIL" lines and "N passed, N failed", writes
# the exit status to /var/lib/lfc-deploy-check/rc and powers the guest off.
# The checkout's path comes on the kernel command line (lfc_source=...), so that the root holds no
# mention of it (run.sh greps the whole root for it before the boot).
set -u
out=/var/lib/lfc-deploy-check
mkdir -p "$out"
passed=0 failed=0
say() { echo "deploy-check: $*"; }
ok() { passed=$((passed + 1)); say "ok: $*"; }
bad() { failed=$((failed + 1)); say "FAIL: $*"; }
finish() {
  say "journal of lfcd (journalctl -u lfcd):"; journalctl -u lfcd -o short-monotonic --no-pager | tail -n 40
  echo "deploy: $passed passed, $failed failed"
  [ "$failed" -eq 0 ]; echo $? > "$out/rc"
  sync
  systemctl poweroff --no-block
  exit 0
}
show() { systemctl show lfcd -p "$1" --value; }
# wait_for SECONDS COMMAND...: polls COMMAND every 0.1 s until it succeeds (0) or time runs out (1).
wait_for() {
  local end=$(( $(date +%s%N) + $1 * 1000000000 ))
  shift
  until "$@"; do [ "$(date +%s%N)" -lt "$end" ] || return 1; sleep 0.1; done
}
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

src=$(sed -n 's/.*lfc_source=\([^ ]*\).*/\1/p' /proc/cmdline)
[ -n "$src" ] || { bad "no lfc_source= on the kernel command line (tests/deploy/run.sh passes it)"; finish; }
say "$(uname -r), $(nproc) CPUs, PID 1 is $(cat /proc/1/comm), lfc $(dpkg-query -W -f='${Version}' lfc)"
[ "$(cat /proc/1/comm)" = systemd ] && ok "systemd is PID 1" || bad "PID 1 is $(cat /proc/1/comm), not systemd"

# --- the source tree is nowhere in this root -------------------------------------------------
if [ -e "$src" ]; then bad "the checkout's path $src exists in the deployed root"; else ok "no $src in the root"; fi
mounts=$(awk '$3 == "9p" && $2 != "/" { print $2 }' /proc/mounts)
[ -z "$mounts" ] && ok "nothing but / over 9p (the deploy root itself)" || bad "9p mounts besides /: $mounts"

# --- vcan0 from the package's networkd files -------------------------------------------------
vcan_up() { ip -o link show vcan0 2>/dev/null | grep -q '<[^>]*\bUP\b'; }
if wait_for 60 vcan_up; then
  idx=$(cat /sys/class/net/vcan0/ifindex)
  nf=$(sed -n 's/^NETWORK_FILE=//p' "/run/systemd/netif/links/$idx" 2>/dev/null)
  [ "$nf" = /usr/lib/systemd/network/80-lfc-vcan0.network ] &&
    ok "vcan0 up, created and configured by systemd-networkd from $nf" ||
    bad "vcan0 up, but networkd names '$nf' as its network file, not the package's 80-lfc-vcan0.network"
else
  bad "vcan0 not up 60 s after boot (networkd: $(systemctl is-active systemd-networkd); $(ip -o link 2>&1 | tr '\n' ' '))"
  finish
fi

# --- start: active (running) through READY=1 -------------------------------------------------
[ "$(show Type)" = notify ] || bad "lfcd.service is Type=$(show Type), not notify: active would not mean READY=1"
t0=$(now_ms)
if ! timeout 120 systemctl start lfcd; then
  bad "systemctl start lfcd failed: $(show ActiveState)/$(show SubState), result $(show Result)"
  finish
fi
state="$(show ActiveState)/$(show SubState)"
pid=$(show MainPID)
if [ "$state" = active/running ] && [ "$pid" -gt 0 ]; then
  ok "systemctl start lfcd: active (running) after READY=1 in $(( $(now_ms) - t0 )) ms, main PID $pid"
else
  bad "after systemctl start lfcd: $state, main PID $pid"; finish
fi

# --- user lfc, RT limits, capabilities, SCHED_FIFO threads, locked memory ---------------------
uid=$(id -u lfc) || bad "no user lfc"
puid=$(awk '/^Uid:/ { print $2 " " $3 " " $4 " " $5 }' "/proc/$pid/status")
[ "$puid" = "$uid $uid $uid $uid" ] && ok "lfcd runs as lfc (uid $uid)" || bad "lfcd's uids are '$puid', lfc is $uid"
limits=$(cat "/proc/$pid/limits")
grep -Eq '^Max realtime priority +90 +90 ' <<<"$limits" && ok "RLIMIT_RTPRIO 90" ||
  bad "RLIMIT_RTPRIO: $(grep 'realtime priority' <<<"$limits")"
grep -Eq '^Max locked memory +unlimited +unlimited ' <<<"$limits" && ok "RLIMIT_MEMLOCK unlimited" ||
  bad "RLIMIT_MEMLOCK: $(grep 'locked memory' <<<"$limits")"
# CAP_IPC_LOCK is bit 14, CAP_SYS_NICE bit 23: 0x804000, and nothing else.
for set in CapEff CapPrm CapAmb CapBnd; do
  v=$(awk -v s="$set:" '$1 == s { print $2 }' "/proc/$pid/status")
  [ "$v" = 0000000000804000 ] && ok "$set = CAP_SYS_NICE CAP_IPC_LOCK" || bad "$set is $v, not 0000000000804000 (CAP_SYS_NICE CAP_IPC_LOCK)"
done
# One pass over lfcd's threads with shell built-ins only (a fork costs much in the emulated guest).
declare -A policy prio
for task in /proc/"$pid"/task/*; do
  read -r comm < "$task/comm" || continue
  read -r stat < "$task/stat" || continue
  # The fields after "(comm) " start at field 3: rt_priority (field 40) and policy (41).
  read -r -a f <<<"${stat##*) }"
  policy[$comm]=${f[38]} prio[$comm]=${f[37]}
done
for t in lfc-mocap lfc-ref lfc-pos lfc-can; do
  if [ -z "${policy[$t]+x}" ]; then
    bad "lfcd has no thread named $t"
  elif [ "${policy[$t]}" = 1 ] && [ "${prio[$t]}" -gt 0 ]; then
    ok "thread $t: SCHED_FIFO priority ${prio[$t]}"
  else
    bad "thread $t: policy ${policy[$t]} priority ${prio[$t]} (SCHED_FIFO is 1)"
  fi
done
lck=$(awk '/^VmLck:/ { print $2 }' "/proc/$pid/status")
[ "${lck:-0}" -gt 0 ] && ok "memory locked: VmLck $lck kB" || bad "VmLck is ${lck:-?} kB: mlockall did not take"

# --- the start line in the journal -------------------------------------------------------------
journal=$(journalctl -u lfcd -o cat --no-pager)
grep -q '/etc/lfc/lfcd.yaml: mission experiment_arc' <<<"$journal" && ok "journalctl -u lfcd holds the start line" ||
  bad "journalctl -u lfcd has no '/etc/lfc/lfcd.yaml: mission experiment_arc' line"
grep -q 'threads up: SCHED_FIFO ok, memory locked yes' <<<"$journal" && ok "journal: threads up, SCHED_FIFO ok, memory locked" ||
  bad "journalctl -u lfcd has no 'threads up: SCHED_FIFO ok, memory locked yes' line"

# --- SIGSTOP: the watchdog restarts lfcd within WatchdogSec ------------------------------------
wd_us=$(show WatchdogUSec)
case "$wd_us" in *ms) wd_ms=${wd_us%ms} ;; *s) wd_ms=$(( ${wd_us%s} * 1000 )) ;; *) wd_ms=$wd_us ;; esac
restarts0=$(show NRestarts)
t_stop=$(date +%s%6N)
kill -STOP "$pid"
# Quiet until the watchdog must have fired: polling systemctl meanwhile keeps PID 1 busy in the
# emulated guest and delays its timer.
sleep $(( wd_ms / 1000 + 2 ))
restarted() { [ "$(show NRestarts)" -gt "$restarts0" ] && [ "$(show SubState)" = running ] && [ "$(show MainPID)" != "$pid" ]; }
if wait_for 90 restarted; then
  ok "restarted: active (running) again, main PID $(show MainPID), $(( ($(date +%s%6N) - t_stop) / 1000 )) ms after SIGSTOP"
else
  bad "not restarted 90 s after SIGSTOP: $(show ActiveState)/$(show SubState), NRestarts $(show NRestarts)"
  kill -CONT "$pid" 2>/dev/null
fi
# When systemd's watchdog fired, from the journal's time stamp of its message: at most
# WatchdogSec after the SIGSTOP, as the last WATCHDOG=1 came at most then (lfcd sends one every
# WatchdogSec/2); 500 ms on top for the emulated guest's timer latency (1.92-2.19 s measured with
# WatchdogSec=2s: lfcd pings often enough that the timer runs out about WatchdogSec after it stops).
wd_line=$(journalctl -u lfcd -o json --no-pager | grep -m1 '"MESSAGE":"[^"]*Watchdog timeout')
# _SOURCE_REALTIME_TIMESTAMP: when the kernel took systemd's message in (journald may read it
# later in the emulated guest); __REALTIME_TIMESTAMP, journald's own, where it is missing.
t_wd=$(sed -n 's/.*"_SOURCE_REALTIME_TIMESTAMP":"\([0-9]*\)".*/\1/p' <<<"$wd_line")
[ -n "$t_wd" ] || t_wd=$(sed -n 's/.*"__REALTIME_TIMESTAMP":"\([0-9]*\)".*/\1/p' <<<"$wd_line")
if [ -z "$t_wd" ]; then
  bad "journalctl -u lfcd has no 'Watchdog timeout' message from systemd"
else
  dt=$(( (t_wd - t_stop) / 1000 ))
  say "watchdog message: $(grep -o '"_\?_\?[A-Z_]*REALTIME_TIMESTAMP":"[0-9]*"' <<<"$wd_line" | tr '\n' ' ')SIGSTOP at $t_stop"
  [ "$dt" -ge 0 ] && [ "$dt" -le $(( wd_ms + 500 )) ] && ok "SIGSTOP: systemd's watchdog fired after $dt ms (WatchdogSec $wd_us)" ||
    bad "SIGSTOP: systemd's watchdog fired $dt ms after it (WatchdogSec $wd_us)"
fi

# --- a broken /etc/lfc/lfcd.yaml: ExecStartPre fails with the key named ------------------------
systemctl stop lfcd
cp -a /etc/lfc/lfcd.yaml /etc/lfc/lfcd.yaml.good
sed -i 's/^output_mode: attitude/output_mode: sideways/' /etc/lfc/lfcd.yaml
grep -q '^output_mode: sideways' /etc/lfc/lfcd.yaml || bad "could not break /etc/lfc/lfcd.yaml (no 'output_mode: attitude' line)"
cursor=$(journalctl --show-cursor -n 0 -o cat --no-pager | sed -n 's/^-- cursor: //p')
if timeout 120 systemctl start lfcd 2>/dev/null; then
  bad "systemctl start lfcd succeeded with output_mode: sideways"
else
  sleep 0.5
  since=$(journalctl -u lfcd -o cat --no-pager --after-cursor="$cursor")
  line=$(grep -m1 'bad config:' <<<"$since")
  if [[ $line == *"/etc/lfc/lfcd.yaml:"*"output_mode"* ]] && ! grep -q 'threads up' <<<"$since" &&
     grep -q 'Control process exited, code=exited, status=2' <<<"$since"; then
    ok "broken lfcd.yaml: ExecStartPre failed (status 2), lfcd not started: $line"
  else
    bad "broken lfcd.yaml: the journal since the start does not show ExecStartPre failing on output_mode:"
    printf '  %s\n' "$since" | tail -n 15
  fi
fi
mv /etc/lfc/lfcd.yaml.good /etc/lfc/lfcd.yaml
systemctl reset-failed lfcd
timeout 120 systemctl start lfcd && [ "$(show SubState)" = running ] &&
  ok "configuration restored: lfcd active (running) again" || bad "lfcd does not start again on the restored configuration"
systemctl stop lfcd
finish

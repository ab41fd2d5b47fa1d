#!/usr/bin/env bash
# check_systemd.sh SYSTEMD_DIR [LFCD_BINARY]
# 1. `systemd-analyze verify` on lfcd.service, with ExecStart's /usr/bin/lfcd replaced by
#    LFCD_BINARY (the build's lfcd; /bin/true when not given) because verify checks that the
#    executable exists. Passes only with exit status 0 AND no diagnostic about the unit.
# 2. Every [Section] Key= of the systemd-networkd files is one systemd-networkd knows (its
#    parser table holds "Section.Key" strings), and can0 gets a BitRate, vcan0 Kind=vcan.
set -euo pipefail
dir=$1
exe=${2:-/bin/true}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

sed "s#/usr/bin/lfcd#$exe#" "$dir/lfcd.service" > "$work/lfcd.service"
grep -q "^ExecStart=$exe " "$work/lfcd.service" || fail "lfcd.service has no ExecStart=/usr/bin/lfcd line"
grep -q "^ExecStartPre=$exe --check-config /etc/lfc/lfcd.yaml" "$work/lfcd.service" ||
  fail "lfcd.service does not check its configuration (ExecStartPre=/usr/bin/lfcd --check-config)"
out=$(cd "$work" && SYSTEMD_LOG_LEVEL=notice systemd-analyze verify --man=no ./lfcd.service 2>&1) || {
  echo "$out" >&2; fail "systemd-analyze verify lfcd.service failed"; }
if echo "$out" | grep -q "lfcd.service"; then echo "$out" >&2; fail "systemd-analyze verify reported problems"; fi
for key in Type=notify Restart=on-failure LimitRTPRIO= LimitMEMLOCK= CPUAffinity= User=lfc WatchdogSec= \
           "RestrictAddressFamilies=AF_CAN AF_NETLINK AF_UNIX AF_INET"; do
  grep -q "^$key" "$dir/lfcd.service" || fail "lfcd.service lacks $key"
done
grep -qE '^(PrivateDevices|PrivateIPC)=yes' "$dir/lfcd.service" && fail "PrivateDevices/PrivateIPC would hide the host's /dev/shm from Fast DDS"
grep -qE '^RestrictRealtime=yes' "$dir/lfcd.service" && fail "RestrictRealtime=yes forbids SCHED_FIFO"
echo "lfcd.service: systemd-analyze verify clean"

networkd=/lib/systemd/systemd-networkd
[ -x "$networkd" ] || fail "$networkd not found (package systemd)"
strings "$networkd" > "$work/keys"
n=0
for f in "$dir"/network/*.network "$dir"/network/*.netdev; do
  section=""
  while IFS= read -r line; do
    line=${line%%#*}
    line=$(echo "$line" | sed 's/[[:space:]]*$//')
    [ -z "$line" ] && continue
    if [[ $line =~ ^\[(.*)\]$ ]]; then section=${BASH_REMATCH[1]}; continue; fi
    key=${line%%=*}
    [ -n "$section" ] || fail "$f: '$line' outside any section"
    grep -qx "$section.$key" "$work/keys" || fail "$f: $section.$key is not a systemd-networkd setting"
    n=$((n + 1))
  done < "$f"
done
grep -q '^BitRate=' "$dir/network/80-lfc-can0.network" || fail "can0 has no BitRate"
grep -q '^Kind=vcan' "$dir/network/80-lfc-vcan0.netdev" || fail "vcan0 netdev is not Kind=vcan"
echo "networkd files: $n settings, all known to systemd-networkd"

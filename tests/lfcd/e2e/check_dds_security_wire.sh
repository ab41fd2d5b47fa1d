#!/usr/bin/env bash
# check_dds_security_wire.sh BIN_DIR KEYSTORE_SCRIPT: no command payload in the clear on the wire
# (issue 19). Both runs put DDS on UDP only (a copy of config/qos/lfc_qos.xml without the shared
# memory transport, so same-host traffic crosses the loopback device) and capture loopback UDP
# with tcpdump while a start_trajectory command naming the trajectory "lfcwiremarker42" is sent:
#   control (domain 156, no security): lfc-topic to lfc-topic; the marker is in the capture, so
#          the capture can see a payload;
#   secured (domain 157, DroneCAN mcast:37): the operator enclave to lfcd with the vehicle
#          enclave; lfcd answers it (the command got through) and the marker is nowhere in the
#          capture.
# Needs tcpdump (scripts/packages.txt) and the right to capture (root or CAP_NET_RAW): without
# either it fails, saying which (a test that cannot look has not shown anything).
. "$(dirname "$0")/security_common.sh"
command -v tcpdump > /dev/null || { echo "FAIL: tcpdump is not installed (scripts/packages.txt)"; exit 1; }
timeout 2 tcpdump -i lo -c 1 -w /dev/null udp > "$tmp/probe.log" 2>&1
grep -qi 'permission\|not permitted' "$tmp/probe.log" && { echo "FAIL: no right to capture on lo (root or CAP_NET_RAW): $(head -1 "$tmp/probe.log")"; exit 1; }
marker=lfcwiremarker42
ks=$tmp/ks
{
  "$keystore" init "$ks" && "$keystore" enclave "$ks" veh --role vehicle && "$keystore" enclave "$ks" op --role operator
} > "$tmp/keystore.log" 2>&1 || { echo "FAIL: keystore"; cat "$tmp/keystore.log"; exit 1; }
sed -e 's#^  <profiles>$#  <profiles>\n    <transport_descriptors><transport_descriptor><transport_id>udp_only</transport_id><type>UDPv4</type></transport_descriptor></transport_descriptors>#' \
    -e 's#^        <name>lfc</name>$#        <name>lfc</name>\n        <userTransports><transport_id>udp_only</transport_id></userTransports>\n        <useBuiltinTransports>false</useBuiltinTransports>#' \
    -e 's#^      <qos>$#      <qos>\n        <data_sharing><kind>OFF</kind></data_sharing>#' \
    "$root/config/qos/lfc_qos.xml" > "$tmp/udp_qos.xml"
grep -q useBuiltinTransports "$tmp/udp_qos.xml" && grep -q '<transport_id>udp_only' "$tmp/udp_qos.xml" &&
  [ "$(grep -c '<data_sharing><kind>OFF' "$tmp/udp_qos.xml")" = 6 ] ||
  { echo "FAIL: config/qos/lfc_qos.xml lost the lines this test edits"; exit 1; }
topic() { timeout 60 "$bin/lfc-topic" --qos "$tmp/udp_qos.xml" "$@"; }
capture_start() {  # capture_start NAME DOMAIN: the UDP ports of that DDS domain (7400 + 250 d ...)
  local base=$((7400 + 250 * $2))
  name=$1
  tcpdump -i lo -U -B 8192 -w "$tmp/$1.pcap" udp portrange $base-$((base + 249)) > "$tmp/$1.tcpdump.log" 2>&1 &
  cap=$!
  pids+=("$cap")
  wait_log "$tmp/$1.tcpdump.log" 'listening on' 10
}
capture_stop() {  # once the capture file has stopped growing: tcpdump has written what it took
  local size=-1 i
  for ((i = 0; i < 50; i++)); do
    sleep 0.2
    [ "$(stat -c %s "$tmp/$name.pcap" 2>/dev/null)" = "$size" ] && break
    size=$(stat -c %s "$tmp/$name.pcap" 2>/dev/null)
  done
  kill -INT "$cap"
  wait "$cap" 2>/dev/null
}
complete() { grep -q '^0 packets dropped by kernel$' "$tmp/$1.tcpdump.log"; }  # complete NAME
packets() { tcpdump -r "$1" 2>/dev/null | wc -l; }

# --- control: no security -----------------------------------------------------------------------
capture_start open 156
topic --domain 156 echo rt/lfc/command --type lfc_msgs/msg/Command --count 1 --timeout 30 > "$tmp/open_echo.out" 2>&1 &
echo_pid=$!
pids+=("$echo_pid")
sleep 1
# No ack comes (no daemon): pub resends every 300 ms for --ack-timeout, so one sample reaches echo.
topic --domain 156 pub rt/lfc/command --command start_trajectory --trajectory $marker --target 0 0 1 --ack-timeout 3 \
  --timeout 20 > "$tmp/open_pub.out" 2>&1
wait "$echo_pid"
capture_stop
check "control: the subscriber got the command" "grep -q $marker $tmp/open_echo.out"
check "control: $(packets "$tmp/open.pcap") packets captured, none dropped by the kernel" "complete open"
check "control: the marker is in the clear on the wire" "grep -aq $marker $tmp/open.pcap"

# --- secured ------------------------------------------------------------------------------------
secure_config lfcd.yaml 157 mcast:37 "$ks/enclaves/veh" "$tmp/lfcd.yaml" "qos_file: $tmp/udp_qos.xml"
capture_start secure 157
start_lfcd "$tmp/lfcd.yaml" "$tmp/lfcd.log"
topic --domain 157 --enclave "$ks/enclaves/op" pub rt/lfc/command --command start_trajectory --trajectory $marker \
  --target 0 0 1 --ack-timeout 10 --timeout 20 > "$tmp/secure_pub.out" 2>&1
kill -TERM "$lfcd_pid"
wait "$lfcd_pid"
capture_stop
check "secured: lfcd answered the command (it got through)" "grep -q \"^ack request_id [0-9]*: rejected: unknown trajectory '$marker'\" $tmp/secure_pub.out"
check "secured: $(packets "$tmp/secure.pcap") packets captured, none dropped by the kernel" \
  "[ $(packets "$tmp/secure.pcap") -gt 10 ] && complete secure"
check "secured: the marker is nowhere on the wire" "! grep -aq $marker $tmp/secure.pcap"
if [ $fail != 0 ]; then
  for f in open_echo.out open_pub.out secure_pub.out open.tcpdump.log secure.tcpdump.log; do echo "--- $f"; tail -5 "$tmp/$f"; done
  echo "--- lfcd"; tail -20 "$tmp/lfcd.log"
fi
exit $fail

#!/usr/bin/env bash
# check_dds_security.sh BIN_DIR KEYSTORE_SCRIPT: DDS Security end to end (issue 19), every
# refusal with a real second process. A keystore (mocap protected) with enclaves veh (vehicle),
# op (operator), view (viewer), mocap (lfc-sim), old (vehicle, expired) and foreign (vehicle
# whose permissions another keystore signed).
#   start: lfcd with the expired enclave, and with the foreign-signed one, exits 2 naming the
#          file and the reason;
#   phase 1 (DDS domain 150, DroneCAN mcast:30, lfcd alone): a participant without security
#          publishing arm never matches lfcd's command reader, gets no ack, and lfcd sees no
#          command; the viewer cannot create a command writer but reads rt/lfc/mode; a forged
#          pose from a participant without security on the protected mocap topic never reaches
#          lfcd (its stats: mocap received 0); the operator's command is answered; the same
#          command (client, request id) sent again by another process is rejected as a replay;
#   phase 2 (domain 151, mcast:31, lfc-sim with the mocap enclave as the vehicle): the operator
#          arms, takes off to hold and lands (SIL), on the authenticated mocap;
#   phase 3 (domain 152, mcast:32, a keystore made with --mocap open, lfcd's mocap protected):
#          Fast DDS 2.9.1's secure participant does not match a pose writer without security;
#   phase 4 (the same, lfcd with dds.security.mocap open): a pose writer without security
#          reaches lfcd (its second, unauthenticated participant), and still cannot command it;
#   phase 5 (domain 153, mcast:33, lfcd alone as fleet vehicle b of the triangle, enclave made
#          with --fleet-vehicle b): a fleet operator (--fleet-vehicle '*') commands it on
#          rt/b/lfc/command and on the fleet's rt/fleet/command, each answered on
#          rt/b/lfc/command_ack; the single vehicle's operator (rt/lfc) can do neither.
# Label unit: any kernel (UDP DroneCAN, no vcan), domains 150-153 and buses mcast:30-33 only.
. "$(dirname "$0")/security_common.sh"
ks=$tmp/ks
{
  "$keystore" init "$ks" --mocap protected &&
    "$keystore" enclave "$ks" veh --role vehicle &&
    "$keystore" enclave "$ks" op --role operator &&
    "$keystore" enclave "$ks" view --role viewer &&
    "$keystore" enclave "$ks" mocap --role mocap &&
    "$keystore" enclave "$ks" old --role vehicle --not-after 2025-01-01T00:00:00 &&
    "$keystore" enclave "$ks" fb --role vehicle --fleet-vehicle b &&
    "$keystore" enclave "$ks" fop --role operator --fleet-vehicle '*' &&
    "$keystore" init "$tmp/other" && "$keystore" enclave "$tmp/other" foreign --role vehicle &&
    cp -r "$ks/enclaves/veh" "$ks/enclaves/foreign" &&
    cp "$tmp/other/enclaves/foreign/permissions.p7s" "$ks/enclaves/foreign/permissions.p7s"
} > "$tmp/keystore.log" 2>&1 || { echo "FAIL: keystore"; cat "$tmp/keystore.log"; exit 1; }

lfcd_config() { secure_config lfcd.yaml "$1" "$2" "$ks/enclaves/$3" "$4"; }  # DOMAIN BUS ENCLAVE OUT

# --- refused at start ---------------------------------------------------------------------------
lfcd_config 150 mcast:30 old "$tmp/old.yaml"
timeout 30 "$bin/lfcd" --config "$tmp/old.yaml" > "$tmp/old.log" 2>&1
rc=$?
check "expired certificate: lfcd exits 2 (exit $rc) naming the file and the date" \
  "[ $rc = 2 ] && grep -qF 'dds.security.enclave: refused: $ks/enclaves/old/cert.pem: certificate expired at 2025-01-01T00:00:00Z' $tmp/old.log"
lfcd_config 150 mcast:30 foreign "$tmp/foreign.yaml"
timeout 30 "$bin/lfcd" --config "$tmp/foreign.yaml" > "$tmp/foreign.log" 2>&1
rc=$?
check "permissions signed by another keystore: lfcd exits 2 (exit $rc) naming the file" \
  "[ $rc = 2 ] && grep -qF '$ks/enclaves/foreign/permissions.p7s: signature does not verify against' $tmp/foreign.log"

topic --domain 150 --enclave "$ks/enclaves/old" list --duration 1 > "$tmp/topic_old.out" 2>&1
rc=$?
check "expired certificate: lfc-topic --enclave exits 2 (exit $rc) naming the file" \
  "[ $rc = 2 ] && grep -qF 'lfc-topic: DDS Security refused: $ks/enclaves/old/cert.pem: certificate expired at 2025-01-01T00:00:00Z' $tmp/topic_old.out"

# --- phase 1: lfcd alone ------------------------------------------------------------------------
lfcd_config 150 mcast:30 veh "$tmp/lfcd.yaml"
"$bin/lfcd" --check-config "$tmp/lfcd.yaml" > "$tmp/check.out" 2>&1
rc=$?
check "lfcd --check-config accepts the vehicle enclave and names it (exit $rc)" \
  "[ $rc = 0 ] && grep -qF 'dds.security.enclave: $ks/enclaves/veh' $tmp/check.out"
start_lfcd "$tmp/lfcd.yaml" "$tmp/lfcd.log"
check "lfcd's start-up line names its enclave" "grep -qF 'DDS Security enclave $ks/enclaves/veh' $tmp/lfcd.log"

topic --domain 150 pub rt/lfc/command --command arm --timeout 5 --ack-timeout 3 > "$tmp/open.out" 2>&1
rc=$?
check "without security: arm never matches lfcd (exit $rc), no ack" \
  "[ $rc = 3 ] && grep -q 'no subscriber on rt/lfc/command' $tmp/open.out && ! grep -q '^ack' $tmp/open.out"

topic --domain 150 --enclave "$ks/enclaves/view" pub rt/lfc/command --type lfc_msgs/msg/Command --example --count 1 \
  --qos-class command > "$tmp/view.out" 2>&1
rc=$?
check "viewer: no command writer (exit $rc), Fast DDS: not in its allow rule" \
  "[ $rc = 3 ] && grep -q 'DDS writer for rt/lfc/command with profile lfc_command_writer could not be created' $tmp/view.out &&
   grep -q 'rt/lfc/command topic not found in allow rule' $tmp/view.out"
topic --domain 150 --enclave "$ks/enclaves/view" pub rt/lfc/command --command arm --timeout 5 > "$tmp/view_cmd.out" 2>&1
rc=$?
check "viewer: no command session either (exit $rc; its ack reader is refused first)" \
  "[ $rc = 3 ] && grep -q 'rt/lfc/command_ack topic not found in allow rule' $tmp/view_cmd.out && ! grep -q '^sent' $tmp/view_cmd.out"
topic --domain 150 --enclave "$ks/enclaves/view" echo rt/lfc/mode --count 1 --timeout 20 > "$tmp/view_mode.out" 2>&1
rc=$?
check "viewer: reads the telemetry (rt/lfc/mode, exit $rc)" "[ $rc = 0 ] && grep -q 'DISARMED' $tmp/view_mode.out"

topic --domain 150 pub rt/vrpn_mocap/lfc1/pose --pose 0 0 1 --rate 100 --count 200 > "$tmp/forged.out" 2>&1
rc=$?
check "forged pose: 200 samples published without security (exit $rc)" "[ $rc = 0 ]"

topic --domain 150 --enclave "$ks/enclaves/op" pub rt/lfc/command --command disarm --client-id 77 --request-id 10 \
  --timeout 20 --ack-timeout 10 > "$tmp/op1.out" 2>&1
check "operator: its command is answered" "grep -q '^ack request_id 10: ' $tmp/op1.out && ! grep -q 'timeout' $tmp/op1.out"
# The replay: another process, same client and request id. It stays up until lfcd has judged
# its command (it may take the first command's ack from the ack history, transient local, at
# once, since that carries the same ids; what lfcd did is in lfcd's log).
mkfifo "$tmp/replay.in"
topic --domain 150 --enclave "$ks/enclaves/op" command rt/lfc/command --timeout 20 --ack-timeout 10 \
  < "$tmp/replay.in" > "$tmp/op2.out" 2>&1 &
replay_pid=$!
pids+=("$replay_pid")
exec 5> "$tmp/replay.in"
wait_log "$tmp/op2.out" '^ready' 60
echo "disarm --client-id 77 --request-id 10" >&5
wait_log "$tmp/lfcd.log" 'rejected on arrival' 30
exec 5>&-
wait "$replay_pid"
check "replay: the same client and request id from another process is rejected" \
  "grep -qF 'command(s) rejected on arrival; last: id 10 from client 000000000000004d: replayed or old request_id 10 from client 000000000000004d (last accepted 10)' $tmp/lfcd.log"

kill -TERM "$lfcd_pid"
wait "$lfcd_pid"
rc=$?
check "lfcd stopped cleanly (exit $rc)" "[ $rc = 0 ]"
check "lfcd saw one command, the operator's" \
  "[ \"\$(grep -c 'command [a-z_]* (id ' $tmp/lfcd.log)\" = 1 ] && grep -q 'command disarm (id 10)' $tmp/lfcd.log"
received=$(jq -r '.mocap.received' "$tmp/stats-150.json" 2>/dev/null)
check "forged pose never reached lfcd (mocap received: $received)" "[ '$received' = 0 ]"

# --- phase 2: the vehicle (lfc-sim) -------------------------------------------------------------
lfcd_config 151 mcast:31 veh "$tmp/lfcd2.yaml"
secure_config sim.yaml 151 mcast:31 "$ks/enclaves/mocap" "$tmp/sim.yaml"
"$bin/lfcd" --config "$tmp/lfcd2.yaml" > "$tmp/lfcd2.log" 2>&1 &
lfcd_pid=$!
pids+=("$lfcd_pid")
"$bin/lfc-sim" --config "$tmp/sim.yaml" --out "$tmp" < /dev/null > "$tmp/sim.log" 2>&1 &
pids+=("$!")
wait_log "$tmp/lfcd2.log" 'threads up' 60
# One operator session for the flight: a command per line, one ack line each.
mkfifo "$tmp/cmd.in"
topic --domain 151 --enclave "$ks/enclaves/op" command rt/lfc/command --timeout 30 --ack-timeout 20 \
  < "$tmp/cmd.in" > "$tmp/fly.out" 2>&1 &
pids+=("$!")
exec 4> "$tmp/cmd.in"
wait_log "$tmp/fly.out" '^ready' 60
send() {  # send COMMAND...: writes one line, waits for its ack line; 0 when accepted
  local before
  before=$(grep -c '^ack request_id' "$tmp/fly.out")
  echo "$*" >&4
  local i
  for ((i = 0; i < 250; i++)); do
    [ "$(grep -c '^ack request_id' "$tmp/fly.out")" -gt "$before" ] && break
    sleep 0.1
  done
  tail -n 1 "$tmp/fly.out" | grep -qE '^ack request_id [0-9]+: accepted'
}
# arm waits for the pre-flight checks (mocap at rate, flight controller and ESCs online)
armed=0
for _ in $(seq 1 10); do send arm && { armed=1; break; }; sleep 2; done
check "operator: arm accepted" "[ $armed = 1 ]"
send takeoff --altitude 1.0
rc=$?
check "operator: takeoff accepted, the vehicle climbs to hold" "[ $rc = 0 ] && wait_log $tmp/lfcd2.log 'transition TAKEOFF -> HOLD: takeoff height reached' 60"
send land
rc=$?
check "operator: land accepted, the vehicle lands and disarms" "[ $rc = 0 ] && wait_log $tmp/lfcd2.log 'transition LAND -> DISARMED: landed' 60"
exec 4>&-
kill -TERM "$lfcd_pid"
wait "$lfcd_pid"
received=$(jq -r '.mocap.received' "$tmp/stats-151.json" 2>/dev/null)
check "the mocap enclave's poses reached lfcd (received: $received)" "[ '${received:-0}' -gt 0 ] 2>/dev/null"

# --- phase 3: a keystore with the mocap open (domain 152, mcast:32, lfcd alone) -----------------
open_ks=$tmp/ks_open
{ "$keystore" init "$open_ks" --mocap open && "$keystore" enclave "$open_ks" veh --role vehicle; } >> "$tmp/keystore.log" 2>&1 ||
  { echo "FAIL: keystore with --mocap open"; exit 1; }
secure_config lfcd.yaml 152 mcast:32 "$open_ks/enclaves/veh" "$tmp/lfcd3.yaml"
start_lfcd "$tmp/lfcd3.yaml" "$tmp/lfcd3.log"
topic --domain 152 pub rt/vrpn_mocap/lfc1/pose --pose 0 0 1 --rate 100 --count 200 > "$tmp/open_pose.out" 2>&1
kill -TERM "$lfcd_pid"
wait "$lfcd_pid"
received=$(jq -r '.mocap.received' "$tmp/stats-152.json" 2>/dev/null)
# Debian 12's Fast DDS 2.9.1 does not honour allow_unauthenticated_participants (eProsima/Fast-DDS
# PR 3385 came later): the secure participant never matches a driver without security, even on
# the topic the governance leaves open. That is why dds.security.mocap open reads the poses
# through a second participant (phase 4). When this fails, Fast DDS has learnt it: docs/dds.md
# and this check say what to change.
check "mocap open in the keystore only: on Fast DDS 2.9.1 the secure participant does not match a driver without security (received: $received)" \
  "[ '$received' = 0 ]"

# --- phase 4: the same keystore, lfcd with dds.security.mocap open (domain 152, mcast:32) --------
secure_config lfcd.yaml 152 mcast:32 "$open_ks/enclaves/veh" "$tmp/lfcd4.yaml"
sed -i "s#^    enclave: $open_ks/enclaves/veh\$#&\n    mocap: open#" "$tmp/lfcd4.yaml"
"$bin/lfcd" --check-config "$tmp/lfcd4.yaml" > "$tmp/check4.out" 2>&1
rc=$?
check "lfcd --check-config names the open mocap (exit $rc)" \
  "[ $rc = 0 ] && grep -qF 'dds.security.mocap: open' $tmp/check4.out"
rm -f "$tmp/stats-152.json"
start_lfcd "$tmp/lfcd4.yaml" "$tmp/lfcd4.log"
check "lfcd's start-up line says the mocap is open (unauthenticated)" \
  "grep -qF 'mocap open (unauthenticated)' $tmp/lfcd4.log && grep -qF 'read without authentication' $tmp/lfcd4.log"
topic --domain 152 pub rt/vrpn_mocap/lfc1/pose --pose 0 0 1 --rate 100 --count 200 --wait-subscribers 1 > "$tmp/open_pose4.out" 2>&1
topic --domain 152 pub rt/lfc/command --command arm --timeout 5 --ack-timeout 3 > "$tmp/open_arm.out" 2>&1
rc=$?
check "mocap open: a participant without security still cannot command (exit $rc)" \
  "[ $rc = 3 ] && grep -q 'no subscriber on rt/lfc/command' $tmp/open_arm.out"
kill -TERM "$lfcd_pid"
wait "$lfcd_pid"
received=$(jq -r '.mocap.received' "$tmp/stats-152.json" 2>/dev/null)
accepted=$(jq -r '.mocap.accepted' "$tmp/stats-152.json" 2>/dev/null)
check "mocap open: a driver without security reaches lfcd (received: $received, accepted: $accepted)" \
  "[ '${received:-0}' -gt 100 ] 2>/dev/null && [ '${accepted:-0}' -gt 100 ] 2>/dev/null"

# --- phase 5: a fleet vehicle (domain 153, mcast:33, lfcd alone) ---------------------------------
"$keystore" enclave "$ks" fbad --role vehicle --fleet-vehicle '*' > "$tmp/fbad.out" 2>&1
rc=$?
check "keystore: a vehicle enclave for every fleet vehicle is refused (exit $rc)" \
  "[ $rc = 2 ] && grep -qF \"only an operator or a viewer acts for every vehicle\" $tmp/fbad.out"
check "keystore: the fleet vehicle's grants are its rt/b/lfc topics and the fleet command" \
  "grep -qF '<topic>rt/b/lfc/command</topic>' $ks/enclaves/fb/permissions.xml &&
   grep -qF '<topic>rt/fleet/command</topic>' $ks/enclaves/fb/permissions.xml &&
   grep -qF '<topic>rt/*/lfc/command</topic>' $ks/enclaves/fop/permissions.xml"
secure_config lfcd.yaml 153 mcast:33 "$ks/enclaves/fb" "$tmp/lfcd5.yaml"
sed -i -e 's#^mission: experiment_arc$#mission: fleet_triangle_sil#' -e 's#^  name: "" #  name: "b" #' "$tmp/lfcd5.yaml"
start_lfcd "$tmp/lfcd5.yaml" "$tmp/lfcd5.log"
check "fleet vehicle b up with its enclave, topics rt/b/lfc/..." \
  "grep -qF 'DDS Security enclave $ks/enclaves/fb' $tmp/lfcd5.log && grep -qF 'fleet: vehicle b (offset' $tmp/lfcd5.log"
topic --domain 153 --enclave "$ks/enclaves/fop" pub rt/b/lfc/command --command disarm --request-id 20 \
  --timeout 20 --ack-timeout 10 > "$tmp/fop1.out" 2>&1
check "fleet operator: its command on rt/b/lfc/command is answered" "grep -q '^ack request_id 20: ' $tmp/fop1.out"
topic --domain 153 --enclave "$ks/enclaves/fop" pub rt/fleet/command --fleet-command arm --vehicles b --request-id 21 \
  --timeout 20 --ack-timeout 10 > "$tmp/fop2.out" 2>&1
check "fleet operator: its fleet command is answered by b" "grep -q '^ack b request_id 21: ' $tmp/fop2.out"
topic --domain 153 --enclave "$ks/enclaves/op" pub rt/fleet/command --fleet-command arm --vehicles b --request-id 22 \
  --timeout 5 --ack-timeout 3 > "$tmp/op5a.out" 2>&1
rc=$?
check "the single vehicle's operator: no fleet command writer (exit $rc)" \
  "[ $rc = 3 ] && grep -q 'rt/fleet/command topic not found in allow rule' $tmp/op5a.out && ! grep -q '^ack' $tmp/op5a.out"
topic --domain 153 --enclave "$ks/enclaves/op" pub rt/b/lfc/command --command disarm --request-id 23 \
  --timeout 5 --ack-timeout 3 > "$tmp/op5b.out" 2>&1
rc=$?
check "the single vehicle's operator: no command to b either (exit $rc)" \
  "[ $rc = 3 ] && grep -q 'rt/b/lfc/command topic not found in allow rule' $tmp/op5b.out && ! grep -q '^ack' $tmp/op5b.out"
kill -TERM "$lfcd_pid"
wait "$lfcd_pid"
check "b saw the fleet operator's two commands and nothing else" \
  "[ \"\$(grep -o 'command [a-z_]* (id [0-9]*)' $tmp/lfcd5.log | sort -u | wc -l)\" = 2 ] && grep -q 'command disarm (id 20)' $tmp/lfcd5.log &&
   grep -q 'command arm (id 21)' $tmp/lfcd5.log"

if [ $fail != 0 ]; then
  for f in fbad.out fop1.out fop2.out op5a.out op5b.out open.out view.out view_cmd.out view_mode.out forged.out op1.out op2.out fly.out old.log foreign.log; do
    echo "--- $f"; tail -5 "$tmp/$f"
  done
  echo "--- lfcd"; tail -20 "$tmp/lfcd.log"; echo "--- lfcd2"; tail -20 "$tmp/lfcd2.log"; echo "--- lfcd3"; tail -10 "$tmp/lfcd3.log"; echo "--- lfcd4"; tail -10 "$tmp/lfcd4.log"; echo "--- lfcd5"; tail -20 "$tmp/lfcd5.log"; echo "--- sim"; tail -10 "$tmp/sim.log"
fi
exit $fail

# Sourced by check_dds_security*.sh (BIN_DIR KEYSTORE_SCRIPT as $1 $2): the work folder and the
# processes to end with it, PASS/FAIL lines, and a shipped config put on a test's domain, bus and
# enclave.
set -u
bin=$1
keystore=$2
root=$(cd "$(dirname "$0")/../../.." && pwd)
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail=0
check() { if eval "$2"; then echo "PASS: $1"; else echo "FAIL: $1"; fail=1; fi; }
topic() { timeout 60 "$bin/lfc-topic" "$@"; }
wait_log() {  # wait_log FILE REGEX SECONDS
  local i
  for ((i = 0; i < $3 * 10; i++)); do grep -qE "$2" "$1" && return 0; sleep 0.1; done
  return 1
}
start_lfcd() {  # start_lfcd CONFIG LOG: lfcd in the background ($lfcd_pid), until it says its threads are up
  "$bin/lfcd" --config "$1" > "$2" 2>&1 &
  lfcd_pid=$!
  pids+=("$lfcd_pid")
  wait_log "$2" 'threads up' 60
}
# secure_config CONFIG DOMAIN BUS ENCLAVE_DIR OUT [DDS_LINE]: config/CONFIG (lfcd.yaml, sim.yaml)
# on DDS domain DOMAIN and DroneCAN bus BUS, with dds.security.enclave ENCLAVE_DIR (and one more
# line DDS_LINE in its dds section), lfcd's stats to $tmp/stats-DOMAIN.json, its onboard logs to
# $tmp/flight_logs-DOMAIN (not the machine's /var/log/lfc).
secure_config() {
  local extra=""
  [ -n "${6:-}" ] && extra="\\n  $6"
  sed -e "s/^  domain_id: 0\$/  domain_id: $2/" -e "s/^  interface: vcan0 /  interface: $3 /" \
      -e "s#^stats_file: \".*\"#stats_file: \"$tmp/stats-$2.json\"#" \
      -e "s#^  folder: /var/log/lfc #  folder: $tmp/flight_logs-$2 #" \
      -e "s#^  topic_prefix: rt/lfc\$#  topic_prefix: rt/lfc$extra\n  security:\n    enclave: $4#" \
      "$root/config/$1" > "$5"
  grep -q "^    enclave: $4\$" "$5" && grep -q "^  interface: $3 " "$5" && grep -q "^  domain_id: $2\$" "$5" &&
    { [ "$1" != lfcd.yaml ] || grep -q "^  folder: $tmp/flight_logs-$2 " "$5"; } ||
    { echo "FAIL: config/$1 lost the lines this test edits"; exit 1; }
}

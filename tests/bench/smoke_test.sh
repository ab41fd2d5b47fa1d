#!/bin/sh
# Smoke run of lfc-bench: a short run must produce every JSON field (figures are not judged).
# usage: smoke_test.sh LFC_BENCH JSON_OUT [LFCD [BACKEND]]
#   with LFCD: stage B too; BACKEND socketcan (needs vcan0), memory (lfcd's in-memory bus, any
#   kernel), mcast (lfcd's can.interface set to the DroneCAN UDP multicast bus mcast:216, any
#   kernel), auto (the default: what lfc-bench picks) or fly (lfcd armed in MISSION on lfc-sim,
#   LFC_SIM, over mcast:217: lfc-bench --vehicle)
# usage: smoke_test.sh LFC_BENCH JSON_OUT LFCD fly LFC_SIM
set -eu
bench=$1
out=$2
daemon=${3:-}
backend=${4:-auto}
sim=${5:-}
rm -f "$out"
config="$(dirname "$0")/../../config/lfcd.yaml"  # the checkout's (the default is config/lfcd.yaml in the working folder)
# Domains of their own, so concurrent DDS tests (and the other smoke runs) do not see our
# traffic: 97 for the hop without lfcd; with lfcd, 99 for the hop and 98 for lfcd itself (a copy
# of config/lfcd.yaml with dds.domain_id changed); flying, 94 and 95 on mcast:217.
if [ -n "$daemon" ]; then
  daemon_config="$out.lfcd.yaml"
  domain=98 hop_domain=99 bus=mcast:216
  [ "$backend" = fly ] && domain=95 hop_domain=94 bus=mcast:217
  sed -e "s/^  domain_id: 0\$/  domain_id: $domain/" -e "s/^  interface: vcan0 /  interface: $bus /" \
    "$config" > "$daemon_config.mcast"
  grep -q "^  domain_id: $domain\$" "$daemon_config.mcast" || { echo "smoke_test: could not set dds.domain_id in $daemon_config"; exit 1; }
  grep -q "^  interface: $bus " "$daemon_config.mcast" || { echo "smoke_test: could not set can.interface"; exit 1; }
  if [ "$backend" = mcast ] || [ "$backend" = fly ]; then mv "$daemon_config.mcast" "$daemon_config"; else
    sed "s/^  interface: $bus /  interface: vcan0 /" "$daemon_config.mcast" > "$daemon_config"; rm -f "$daemon_config.mcast"; fi
  if [ "$backend" = fly ]; then
    # From the checkout's root: the configs name the QoS file and scenarios relative to it.
    (cd "$(dirname "$0")/../.." && "$bench" --config "$config" --duration-s 4 --slice-ms 500 --domain $hop_domain \
      --daemon "$daemon" --daemon-config "$daemon_config" --vehicle "$sim" --json "$out")
  else
    "$bench" --config "$config" --duration-s 4 --slice-ms 500 --domain $hop_domain --daemon "$daemon" --daemon-config "$daemon_config" \
      --can-backend "$([ "$backend" = mcast ] && echo socketcan || echo "$backend")" --json "$out"
  fi
else
  "$bench" --config "$config" --duration-s 3 --slice-ms 500 --domain 97 --json "$out"
fi
command -v jq >/dev/null || { echo "smoke_test: jq is required (scripts/packages.txt)"; exit 1; }
fail=0
check() {  # check JQ_EXPR DESCRIPTION: the expression must evaluate to true
  if [ "$(jq -r "$1" "$out")" != "true" ]; then
    echo "smoke_test: FAILED: $2 ($1)"
    fail=1
  fi
}
P='(.count|type=="number") and (.overflows|type=="number") and (.p50_us|type=="number") and (.p99_us|type=="number") and (if .count >= 10000 then (.p999_us|type=="number") else .p999_us == null end) and (.max_us|type=="number") and (.mean_us|type=="number")'
check '.tool == "lfc-bench"' "tool name"
if [ -n "$daemon" ]; then
  check ".stages.e2e | $P" "e2e percentiles"
  check '.stages.e2e.count > 0' "e2e has samples"
  check '(.daemon.ran == true) and (.daemon.cpu_percent_of_one_core|type=="number") and (.daemon.rss_mib|type=="number")' "daemon figures"
  check '.ratios.e2e_p99_over_dds_p99 | type == "number"' "e2e ratio"
  check '.stages.e2e_stages | keys == ["can_write_to_can_receive","dds_receive_to_reference","position_to_can_write","publish_to_dds_receive","reference_to_position"]' "every e2e stage"
  check "all(.stages.e2e_stages[]; ($P) and (.count > 0))" "e2e stage percentiles with samples"
  check '.daemon.alloc_violations | (. == null) or (type == "number")' "daemon allocation count"
  if [ "$backend" = fly ]; then
    check '(.daemon.armed == true) and (.daemon.landed == true)' "lfcd flew armed in MISSION and landed"
    check '.daemon.note | test("MISSION")' "the note says the flight"
    check '.machine.can_backend == "udp_multicast"' "CAN backend udp_multicast"
  else
    check '(.daemon.armed == false) and (.daemon.landed == false)' "lfcd disarmed"
  fi
  check ".stages.chain_dds_receive_to_can_write | ($P) and (.count > 0)" "lfcd's chain"
  if [ "$backend" = auto ]; then
    check '.machine.can_backend == "socketcan" or .machine.can_backend == "memory"' "CAN backend named"
  elif [ "$backend" = fly ]; then
    check '.machine.can_backend_note | test("mcast:217")' "the note names the bus"
  elif [ "$backend" = mcast ]; then
    check '.machine.can_backend == "udp_multicast"' "CAN backend udp_multicast"
    check '.machine.can_backend_note | test("mcast:216")' "the note names the bus"
  else
    check ".machine.can_backend == \"$backend\"" "CAN backend $backend"
  fi
  check '(.machine.can_backend_note|type=="string") and (.machine.can_backend_note|length > 0)' "CAN backend note"
else
  check '.machine.can_backend == "none"' "no CAN backend without stage B"
  check '.stages.e2e_stages == {}' "no e2e stages without stage B"
  check '.stages.chain_dds_receive_to_can_write == null' "no chain without stage B"
fi
check '(.machine.cpus > 0) and (.machine.kernel|type=="string") and (.machine.load == false) and (.machine.duration_s > 0) and (.machine.slice_ms == 500) and (.machine.rounds >= 1) and (.machine.slices_per_round >= 3) and (.machine.can_backend|type=="string")' "machine block"
check ".stages.dds_hop | $P" "dds_hop percentiles"
check '.stages.dds_hop.count > 0' "dds_hop has samples"
check '(.stages.e2e == null) or (.stages.e2e | '"$P"')' "e2e percentiles or null"
check '.stages.e2e_stages | type == "object"' "e2e_stages object"
check '.dds_received > 0' "dds_received"
check '.loops | length == 4' "four loops"
check '[.loops[].name] == ["mocap_input","reference_generator","position_loop","can_interface"]' "loop names"
check "all(.loops[]; (.priority > 0) and (.interval_us > 0) and (.got_fifo|type==\"boolean\") and (.wakeup | $P) and (.cyclictest | $P) and (.wakeup.count > 0) and (.cyclictest.count > 0) and ((.ratio_p99 == null) or (.ratio_p99|type==\"number\")))" "loop figures"
check '.ratios | has("e2e_p99_over_dds_p99")' "e2e ratio key"
check '.ratios.wakeup_p99_over_cyclictest_p99 | keys | length == 4' "per-loop ratios"
check '(.daemon.ran|type=="boolean") and (.daemon.armed|type=="boolean") and (.daemon.landed|type=="boolean") and (.daemon.note|type=="string") and (.daemon|has("cpu_percent_of_one_core")) and (.daemon|has("rss_mib")) and (.daemon|has("peak_rss_mib")) and (.daemon|has("alloc_violations"))' "daemon block"
check '.bench_rt_alloc_violations | type == "number"' "bench allocation count"
check '[.goals[].name] == ["e2e_p99_over_dds_p99","wakeup_p99_over_cyclictest_p99.mocap_input","wakeup_p99_over_cyclictest_p99.reference_generator","wakeup_p99_over_cyclictest_p99.position_loop","wakeup_p99_over_cyclictest_p99.can_interface","daemon_cpu_percent_of_one_core","daemon_rss_mib","daemon_rt_alloc_violations","chain_dds_receive_to_can_write_p50_us","chain_dds_receive_to_can_write_p99_us"]' "goal names"
check 'all(.goals[]; (.limit|type=="string") and has("value") and has("pass") and ((.value == null) == (.pass == null)))' "goal entries"
[ "$fail" = 0 ] && echo "smoke_test: every field present"
exit "$fail"

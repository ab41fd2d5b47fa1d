#!/usr/bin/env bash
# tests/scenario/latency-grid.sh BIN_DIR OUT_DIR [SCENARIO...]: the sensing grid of
# docs/guidance.md. Flies each scenario (default: the two whose leader stays inside a zone,
# hover_in_wide_zone and hover_above_table, and the paper's experiment_arc) offline with
# lfc-scenario, sensing as the daemon does (its sensing: section: mocap at 50 and 100 Hz, 0, 10,
# 20 and 30 ms of latency, 0.5 mm of noise, 1 ms of jitter, seed 1), once with the shipped gains
# (field at the reference) and once with `field_at: vehicle` (the field where the paper puts it,
# this generator's first version), and prints one markdown table per scenario: swing (peak-to-peak
# clearance over the last 5 s to an obstacle whose zone holds the vehicle throughout them; 0 when
# none does), min clearance and max tilt. Deterministic: the same binary gives the same table.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: tests/scenario/latency-grid.sh BIN_DIR OUT_DIR [SCENARIO...]" >&2; exit 2; }
bin=$1 out=$2
shift 2
root=$(cd "$(dirname "$0")/../.." && pwd)
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(hover_in_wide_zone hover_above_table experiment_arc)
command -v jq >/dev/null || { echo "latency-grid: jq is needed" >&2; exit 2; }
mkdir -p "$out"

# The two gain sets: as shipped, and with the field evaluated at the vehicle.
cp "$root/config/gains/default.yaml" "$out/gains_reference.yaml"
sed 's/^\(  *field_at: *\)reference/\1vehicle/' "$root/config/gains/default.yaml" > "$out/gains_vehicle.yaml"
grep -q 'field_at: *vehicle' "$out/gains_vehicle.yaml" || { echo "latency-grid: no field_at key in config/gains/default.yaml" >&2; exit 1; }

cell() {  # cell DIR: "swing, clearance, tilt"
  local s=$1/summary.json
  printf '%.1f mm, %.3f m, %.0f deg' "$(jq '.swing_m * 1000' "$s")" "$(jq .min_clearance_m "$s")" "$(jq .max_tilt_deg "$s")"
}

for sc in "${scenarios[@]}"; do
  src="$root/config/scenarios/$sc.yaml"
  [ -f "$src" ] || { echo "latency-grid: no scenario $src" >&2; exit 2; }
  echo
  echo "### $sc"
  echo
  echo "| mocap | latency | field at the reference (shipped) | field at the vehicle |"
  echo "|---|---|---|---|"
  for hz in 100 50; do
    for lat in 0 10 20 30; do
      row="| $hz Hz | $lat ms |"
      for at in reference vehicle; do
        dir="$out/$sc-$hz-$lat-$at"
        mkdir -p "$dir"
        # The scenario with its gains and sensing replaced (keys at the top level of its file).
        grep -vE '^(gains|sensing):' "$src" > "$dir/scenario.yaml"
        printf 'gains: %s\nsensing: {mocap_rate_hz: %s, mocap_latency_ms: %s, mocap_noise_m: 0.0005, mocap_jitter_ms: 1, seed: 1}\n' \
          "$out/gains_$at.yaml" "$hz" "$lat" >> "$dir/scenario.yaml"
        "$bin/lfc-scenario" --scenario "$dir/scenario.yaml" --out "$dir" --no-plots > "$dir/run.log" 2>&1 ||
          { echo "latency-grid: $dir failed: $(tail -1 "$dir/run.log")" >&2; exit 1; }
        row+=" $(cell "$dir") |"
      done
      echo "$row"
    done
  done
done

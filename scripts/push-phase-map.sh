#!/usr/bin/env bash
# Falls after a push on the MuJoCo Nao by the phase of the step it hits, with and without
# reactive stepping (docs/experiments.md, "Push direction and phase").
#
#   scripts/push-phase-map.sh AZIMUTH_DEG FORCE_N [SEEDS] [TRIALS] [OUT]
#
# Runs `rstep experiment push --azimuth AZIMUTH_DEG --push-force FORCE_N --trials TRIALS` once
# per seed (default seeds "1 2 3 4", 30 trials each way, out/push-phase-map), then prints the
# pooled falls per configuration and per tenth of the draw window: the push starts at
# 6.5 s + draw * 0.5 s, one step cycle (the gait phases of each tenth: docs/experiments.md).
# Needs a build (scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then
  echo "usage: $0 AZIMUTH_DEG FORCE_N [SEEDS] [TRIALS] [OUT]" >&2
  exit 2
fi
azimuth=$1
force=$2
seeds=${3:-1 2 3 4}
trials=${4:-30}
out=${5:-out/push-phase-map}
rstep=build/app/rstep
if [ ! -x "$rstep" ]; then
  echo "$0: $rstep not found: run scripts/build.sh first" >&2
  exit 2
fi
jobs=$(nproc)
[ "$jobs" -gt 64 ] && jobs=64  # --jobs is at most 64
csvs=()
for seed in $seeds; do
  dir="$out/azimuth${azimuth}_force${force}_seed${seed}"
  echo "seed $seed: $rstep experiment push --trials $trials --jobs $jobs --seed $seed" \
    "--push-force $force --azimuth $azimuth --out $dir" >&2
  "$rstep" experiment push --trials "$trials" --jobs "$jobs" --seed "$seed" \
    --push-force "$force" --azimuth "$azimuth" --out "$dir" >/dev/null
  csvs+=("$dir/trials.csv")
done
# trials.csv: column 2 configuration, 4 draw in [0, 1), 12 fell (0/1).
awk -F, -v azimuth="$azimuth" -v force="$force" '
  FNR == 1 { next }
  {
    c = $2; b = int($4 * 10); if (b > 9) b = 9
    n[c, b]++; f[c, b] += $12; total[c]++; falls[c] += $12; seen[c] = 1
  }
  END {
    printf "azimuth %s deg, %s N for 0.1 s\n\n", azimuth, force
    printf "| configuration | falls / trials |"
    for (b = 0; b < 10; b++) printf " draw %.1f-%.1f |", b / 10, (b + 1) / 10
    printf "\n|---|---|"
    for (b = 0; b < 10; b++) printf "---|"
    printf "\n"
    split("reactive no_reactive", order, " ")
    for (i = 1; i <= 2; i++) {
      c = order[i]
      if (!(c in seen)) continue
      printf "| %s | %d / %d |", c, falls[c], total[c]
      for (b = 0; b < 10; b++) printf " %d/%d |", f[c, b], n[c, b]
      printf "\n"
    }
  }' "${csvs[@]}"

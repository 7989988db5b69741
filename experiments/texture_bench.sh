#!/usr/bin/env bash
# The texture generator's step costs against PyTorch (docs/performance.md, "StyleGAN2Step and StyleGAN2R1Step"):
# ROUNDS rounds (default 3), each one: the load, ../shared/bench/torch_ref/bench_stylegan2.py's nonfused variant,
# the load, headforge-bench's StyleGAN2 cases one process each (StyleGAN2Step, StyleGAN2R1Step, StyleGAN2DRealStep)
# under /usr/bin/time -v for the peak memory, the load; 2 threads each, the two engines alternating. HF_BASE, when
# set, names a second headforge-bench (another build, for an A/B) run right after ours in every round. A
# headforge-bench that runs no case gives the process's own memory (the baseline subtracted from its peaks, as
# rss_after_import_mib is for torch). Run from the repository root after building; OUT (default
# /tmp/texture_bench) and TAG (default 1) name the outputs.
set -euo pipefail
OUT=${OUT:-/tmp/texture_bench}
TAG=${TAG:-1}
ROUNDS=${ROUNDS:-3}
ROOT=$(pwd)
mkdir -p "$OUT"
hf_cases() {  # $1: binary, $2: label, $3: round
  for c in StyleGAN2Step StyleGAN2R1Step StyleGAN2DRealStep NoCase; do
    HEADFORGE_THREADS=2 /usr/bin/time -v "$1" --benchmark_filter="^$c/" --benchmark_format=json \
      > "$OUT/${2}_${TAG}_$3_$c.json" 2> "$OUT/${2}_${TAG}_$3_$c.time"
  done
}
for r in $(seq 1 "$ROUNDS"); do
  uptime > "$OUT/load_${TAG}_$r.txt"
  (cd ../shared/bench/torch_ref && BENCH_THREADS=2 BENCH_ITERS=5 BENCH_VARIANTS=nonfused /usr/bin/python3 bench_stylegan2.py) \
    > "$OUT/torch_${TAG}_$r.json"
  uptime >> "$OUT/load_${TAG}_$r.txt"
  hf_cases "$ROOT/build/headforge-bench" hf "$r"
  uptime >> "$OUT/load_${TAG}_$r.txt"
  if [[ -n "${HF_BASE:-}" ]]; then
    hf_cases "$HF_BASE" base "$r"
    uptime >> "$OUT/load_${TAG}_$r.txt"
  fi
done
# The medians over the rounds: ms per step, the ratio torch / headforge (> 1: headforge faster), the peak memory
# of each process less its baseline (MiB).
/usr/bin/python3 - "$OUT" "$TAG" "$ROUNDS" <<'PY'
import json, re, statistics, sys, os
out, tag, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
med = statistics.median
def rss(path):
    return int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(path).read()).group(1)) / 1024
def hf(label, r, case):
    j = json.load(open(f"{out}/{label}_{tag}_{r}_{case}.json"))
    return j["benchmarks"][0]["real_time"], rss(f"{out}/{label}_{tag}_{r}_{case}.time") - rss(f"{out}/{label}_{tag}_{r}_NoCase.time")
labels = ["hf"] + (["base"] if os.path.exists(f"{out}/base_{tag}_1_NoCase.time") else [])
t = {k: [] for k in ["gd", "r1", "dr", "gd_mem", "r1_mem"]}
h = {l: {k: [] for k in ["gd", "r1", "dr", "gd_mem", "r1_mem", "dr_mem"]} for l in labels}
for r in range(1, rounds + 1):
    j = json.loads(open(f"{out}/torch_{tag}_{r}.json").read().strip().splitlines()[-1])
    v = j["nonfused"]
    t["gd"].append(v["gd_step_ms"]); t["r1"].append(v["r1_step_ms"]); t["dr"].append(v["d_real_step_ms"])
    t["gd_mem"].append(v["rss_peak_after_gd_mib"] - j["rss_after_import_mib"])
    t["r1_mem"].append(v["rss_peak_mib"] - j["rss_after_import_mib"])
    for l in labels:
        for case, k in [("StyleGAN2Step", "gd"), ("StyleGAN2R1Step", "r1"), ("StyleGAN2DRealStep", "dr")]:
            ms, mem = hf(l, r, case)
            h[l][k].append(ms); h[l][k + "_mem"].append(mem)
    print(f"round {r}: load", " / ".join(x.split("load average:")[1].split(",")[0].strip()
                                        for x in open(f"{out}/load_{tag}_{r}.txt")),
          "| torch gd/r1/dr ms", t["gd"][-1], t["r1"][-1], t["dr"][-1],
          "|", " | ".join(f"{l} gd/r1/dr ms {h[l]['gd'][-1]:.0f} {h[l]['r1'][-1]:.0f} {h[l]['dr'][-1]:.0f}" for l in labels))
for k in ["gd", "r1", "dr"]:
    print(f"median {k}: torch {med(t[k]):.0f} ms", " ".join(
        f"{l} {med(h[l][k]):.0f} ms (torch/{l} {med(t[k]) / med(h[l][k]):.2f}x, per round "
        + ", ".join(f"{a / b:.2f}" for a, b in zip(t[k], h[l][k])) + ")" for l in labels))
print(f"peak MiB over baseline: torch gd {med(t['gd_mem']):.0f}, torch gd+r1 {med(t['r1_mem']):.0f};",
      " ".join(f"{l} gd {med(h[l]['gd_mem']):.0f} r1 {med(h[l]['r1_mem']):.0f} dr {med(h[l]['dr_mem']):.0f}" for l in labels))
PY

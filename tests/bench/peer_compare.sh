#!/bin/bash
# Side by side with the scikit-learn peer (issue 7): generates the peer's inputs for each scan
# count, runs the peer (refit fixed, OpenBLAS one thread, its README's malloc settings) and
# `auf recover-peer` (one thread, then both cores, then one thread with the peer's refit rule,
# --refit relative, then one thread with the lost readings refined by the detection GP,
# --refine-lost) on the same files, and prints time per stage, the ratio and the quality figures
# of both.
#
#   tests/bench/peer_compare.sh [BUILD_DIR] [N ...]      (default: build 300 1000 3000)
#
# Needs ../shared/peers/sklearn_ref and Debian's python3-sklearn (apt-get install python3-sklearn).
# The peer takes minutes at 3000 scans; run it on an otherwise idle machine.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-build}"; shift || true
counts=("$@"); [ ${#counts[@]} -gt 0 ] || counts=(300 1000 3000)
peer="$here/../shared/peers/sklearn_ref"
[ -d "$peer" ] || { echo "peer not found at $peer" >&2; exit 2; }
auf="$here/$build/gui-headless/auf"
[ -x "$auf" ] || { echo "build auf first (./setup.sh test or cmake --build $build)" >&2; exit 2; }
py=/usr/bin/python3
work="${AUF_BENCH_DIR:-/tmp/auf_peer_bench}"
mkdir -p "$work"
if [ ! -d "$work/openblas" ]; then
  (cd "$work" && apt-get download libopenblas0-pthread >/dev/null && dpkg -x libopenblas0-pthread_*.deb openblas)
fi
for n in "${counts[@]}"; do
  data="$work/n$n"
  [ -f "$data/scans.csv" ] || "$py" "$peer/gen.py" --n "$n" --aps 10 --seed 1 --out "$data" >/dev/null
  if [ ! -f "$work/peer$n/timings.json" ]; then
    (cd "$peer" && LD_LIBRARY_PATH="$work/openblas/usr/lib/x86_64-linux-gnu/openblas-pthread" OPENBLAS_NUM_THREADS=1 \
      MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=4294967296 \
      "$py" pipeline.py --data "$data" --out "$work/peer$n" --refit fixed >/dev/null 2>"$work/peer$n.err")
  fi
  "$auf" -q recover-peer "$data" --out "$work/auf${n}_t1" --threads 1 >/dev/null
  "$auf" -q recover-peer "$data" --out "$work/auf${n}_t2" --threads 2 >/dev/null
  "$auf" -q recover-peer "$data" --out "$work/auf${n}_rel" --threads 1 --refit relative >/dev/null
  "$auf" -q recover-peer "$data" --out "$work/auf${n}_refine" --threads 1 --refine-lost >/dev/null
done
"$py" - "$work" "${counts[@]}" <<'PY'
import json, sys
work, counts = sys.argv[1], sys.argv[2:]
stages = ["a_svr", "b_gp_detect", "c_prev_recovery", "d_gp_map"]
def load(d):
    t = json.load(open(f"{d}/timings.json"))["timings_s"]
    q = json.load(open(f"{d}/quality.json"))
    return t, q
def quality(q):
    b = q["b_detection_measured_cells"]
    return (q["a_lost_recovery_final_db"]["all"]["rmse_vs_clean"], b["precision"], b["recall"],
            q["d_map"]["24"]["rmse_vs_clean"], q["d_map"]["5"]["rmse_vs_clean"])
print(f"{'n':>5} {'run':<10}" + "".join(f"{s:>16}" for s in stages) + f"{'a-d s':>9}{'ratio':>8}"
      f"{'lost dB':>9}{'prec':>7}{'recall':>7}{'map24':>7}{'map5':>7}")
for n in counts:
    pt, pq = load(f"{work}/peer{n}")
    peer_total = sum(pt[s] for s in stages)
    for name, d in [("peer", f"{work}/peer{n}"), ("auf 1 thr", f"{work}/auf{n}_t1"), ("auf 2 thr", f"{work}/auf{n}_t2"),
                    ("auf rel", f"{work}/auf{n}_rel"), ("auf refine", f"{work}/auf{n}_refine")]:
        t, q = load(d)
        total = sum(t[s] for s in stages)
        print(f"{n:>5} {name:<10}" + "".join(f"{t[s]:>16.3f}" for s in stages) + f"{total:>9.2f}{peer_total / total:>8.1f}"
              + "".join(f"{v:>9.3f}" if i == 0 else f"{v:>7.3f}" for i, v in enumerate(quality(q))))
PY

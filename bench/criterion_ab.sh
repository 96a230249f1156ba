#!/usr/bin/env bash
# criterion_ab.sh: the criterion benches of dogfight-core before (BEFORE=worktree of the old commit)
# and after (AFTER, default the current directory), interleaved A B A B per bench file so both see the same machine state.
# Medians from target/criterion/*/new/estimates.json into $OUT/{A,B}{1,2}.tsv; a Markdown table.
set -u
OUT=$(realpath -m "${OUT:-target/bench-ab}"); export OUT; mkdir -p "$OUT"
ARGS="--warm-up-time 1 --measurement-time ${MT:-4} --noplot"
collect() { # dir tag
  find $1/target/criterion -path '*/new/estimates.json' | while read f; do
    name=${f#$1/target/criterion/}; name=${name%/new/estimates.json}
    python3 -c "import json,sys; print(sys.argv[1]+'\t'+str(json.load(open(sys.argv[2]))['median']['point_estimate']))" "$name" "$f"
  done >> $OUT/$2.tsv
}
rm -f $OUT/*.tsv
for round in 1 2; do
  for b in ${BENCHES:-backward engage shoot sweep quartic kind ode}; do
    for side in A B; do
      dir=${BEFORE:?worktree of the before commit}; [ $side = B ] && dir=${AFTER:-$PWD}
      rm -rf $dir/target/criterion
      (cd $dir && cargo bench -q --locked -p dogfight-core --bench $b -- $ARGS > $OUT/log_${side}_${b}_$round.txt 2>&1)
      collect $dir $side$round
    done
  done
done
python3 - <<'PY'
import collections, statistics, glob, os
d = collections.defaultdict(lambda: collections.defaultdict(list))
for f in glob.glob(os.environ.get('OUT','target/bench-ab')+'/[AB][12].tsv'):
    side = f.split('/')[-1][0]
    for line in open(f):
        n, v = line.rstrip('\n').split('\t'); d[n][side].append(float(v))
print("| bench | before (e9e3010) | after | after/before |")
print("|---|---|---|---|")
def fmt(ns):
    for u, s in (("s",1e9),("ms",1e6),("µs",1e3)):
        if ns >= s: return f"{ns/s:.3g} {u}"
    return f"{ns:.3g} ns"
for n in sorted(d):
    a, b = d[n]['A'], d[n]['B']
    if not a or not b: continue
    ma, mb = statistics.median(a), statistics.median(b)
    print(f"| {n} | {fmt(ma)} | {fmt(mb)} | {mb/ma:.3f} |")
PY

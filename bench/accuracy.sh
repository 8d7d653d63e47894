#!/bin/sh
# README's accuracy table: eta in double (the default fast path) against the whole mapping in
# long double (--precision extended), and the energy error, for the chains of the table.
# Usage: bench/accuracy.sh [build/restitution]   (about a minute)
EXE=${1:-build/restitution}
PY=${PYTHON:-/usr/bin/python3}
echo "chain | eta (double) energy_error | eta (extended) | abs difference"
for args in "--n 100" "--n 1000" "--n 3000" "--n 10000" "--preset cushioned --n 33 --ratio 0.2" \
            "--preset cushioned --n 333 --ratio 0.2" "--preset cushioned --n 1001 --ratio 0.2"; do
  d=$($EXE hard $args --json | $PY -c "import json,sys; d=json.load(sys.stdin); print(repr(d['eta']), d['energy_error'])")
  e=$($EXE hard $args --precision extended --json | $PY -c "import json,sys; print(repr(json.load(sys.stdin)['eta']))")
  diff=$($PY -c "print('%.2g' % abs(float('${d%% *}') - float('$e')))")
  echo "$args | $d | $e | $diff"
done

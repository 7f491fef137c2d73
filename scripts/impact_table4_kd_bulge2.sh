#!/bin/bash
# The inverse-flight Table IV particles under the Krieger-Dougherty law with --remesh-bulge 2,
# over the reproducibility variants (d/24, d/20, d/28, V x 0.995, V x 1.005); one line per run:
# target melted fraction, variant, status, xi, xi_bulk, remeshes, fragmentation, wall s, failure.
# ~8 min on two cores, after `cargo build --release`. Output: data/studies/impact-table4-kd-bulge2.txt
T=$(mktemp -d)
cd "$(dirname "$0")/.."
for a in 0.36 0.83; do
  target/release/flight --scene data/scenes/flight-table4-$a.json > "$T/p-$a.json"
  v=$(python3 -c "import json; print(json.load(open('$T/p-$a.json'))['impact_velocity_m_s'])")
  for var in "d24|" "d20|--mesh-size-over-d 0.05" "d28|--mesh-size-over-d 0.03571428571428571" "v0.995|--velocity-m-s $(python3 -c "print($v*0.995)")" "v1.005|--velocity-m-s $(python3 -c "print($v*1.005)")"; do
    name=${var%%|*}; args=${var#*|}
    target/release/impact --mushy-viscosity krieger-dougherty --remesh-bulge 2 $args < "$T/p-$a.json" 2>/dev/null | python3 -c "import json,sys; d=json.load(sys.stdin); print('$a $name', d.get('status'), d.get('xi'), d.get('xi_bulk'), d.get('remeshes'), (d.get('fragmentation') or {}).get('flagged'), round(d.get('wall_s') or 0), str(d.get('failed'))[:120])"
  done
done

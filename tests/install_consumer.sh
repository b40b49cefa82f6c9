#!/usr/bin/env bash
# Installs the build under a fresh prefix, builds tests/consumer against it with
# find_package(frictionlab), runs it, and runs the installed program.
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source/tests/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
"$work/prefix/bin/frictionlab" --version
test -f "$work/prefix/include/frictionlab/strategy.hpp"
# The installed program finds its installed plot script (no source tree needed).
"$work/prefix/bin/frictionlab" figure3 --masses 1 --out "$work/figure3" >/dev/null
test -s "$work/figure3/figure3.png"
# The Python module, where Debian's python3 finds it under the prefix (when it was built).
if [ -d "$work/prefix/lib/python3/dist-packages/frictionlab" ]; then
  (cd "$work" && PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 -c \
    'import frictionlab; r = frictionlab.simulate(method="event-cvode", jack_mass_kg=10); assert r.trajectory.x_m.iloc[-1] > 0.199'
  )
fi
echo "install: consumer built and ran against $work/prefix"

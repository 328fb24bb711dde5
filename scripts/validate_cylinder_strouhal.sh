#!/usr/bin/env bash
# Heavier validation, outside CI: vortex shedding behind a circular cylinder at Re = 100.
# Runs hmb on examples/hmb/cylinder_re100.toml (O-grid, dual time stepping, M = 0.2 with
# low-Mach preconditioning), takes the lift coefficient C_L = cylinder_C_y from the loads CSV,
# discards the transient (t < T_SKIP) and measures the shedding period from the upward zero
# crossings of C_L (linear interpolation), St = D / (U T) = 1 / T_nd. Compares with
# St_ref = 0.165 (Williamson 1996: 0.164-0.166 at Re = 100; Roshko 1954:
# 0.212 (1 - 21.2 / Re) = 0.167) and prints PASS or FAIL with the tolerance.
#
# Usage: scripts/validate_cylinder_strouhal.sh
# Environment: NP (MPI ranks, 2), STEPS (override [time] steps, e.g. 400 for a quick look),
#   T_SKIP (transient to discard in D/U, default: the first 40 % of the run),
#   TOL (absolute St tolerance, 0.012), SKDI_BUILD_DIR (build), OUT (out/cylinder_re100).
# Takes about 4 minutes on 2 cores (1000 steps of a 12 288-cell grid).
set -euo pipefail
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${SKDI_BUILD_DIR:-$repo_root/build}"
np="${NP:-2}"
tol="${TOL:-0.012}"
st_ref=0.165
out="${OUT:-$repo_root/out/cylinder_re100}"

if ! command -v cmake >/dev/null || ! command -v mpirun >/dev/null || [ ! -f "$build_dir/CMakeCache.txt" ]; then
  "$repo_root/scripts/setup.sh"
fi
cmake --build "$build_dir" -j "${SKDI_JOBS:-$(nproc)}" --target hmb_app
hmb="$build_dir/apps/hmb/hmb"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

mkdir -p "$out"
case_file="$out/cylinder_re100.toml"
sed -e "s|^directory = .*|directory = \"$out\"|" "$repo_root/examples/hmb/cylinder_re100.toml" > "$case_file"
if [ -n "${STEPS:-}" ]; then sed -i "s|^steps = .*|steps = $STEPS|" "$case_file"; fi
echo "validate_cylinder_strouhal: running hmb on $np ranks, output in $out"
mpirun -np "$np" --oversubscribe "$hmb" "$case_file" | tee "$out/hmb.log"

loads="$out/cylinder_loads.csv"
awk -F, -v t_skip="${T_SKIP:-}" -v st_ref="$st_ref" -v tol="$tol" '
  /^#/ { next }
  !header { for (i = 1; i <= NF; ++i) { if ($i == "time_nd") ct = i; if ($i == "cylinder_C_y") cl = i }
            header = 1; if (!ct || !cl) { print "FAIL: no time_nd / cylinder_C_y column"; exit 2 }
            next }
  { n++; t[n] = $ct; c[n] = $cl }
  END {
    if (n < 10) { print "FAIL: only " n " steps in the loads CSV"; exit 1 }
    if (t_skip == "") t_skip = t[1] + 0.4 * (t[n] - t[1])
    mean = 0; m = 0
    for (i = 1; i <= n; ++i) if (t[i] >= t_skip) { mean += c[i]; m++ }
    mean /= m
    amp = 0; k = 0
    for (i = 2; i <= n; ++i) {
      if (t[i - 1] < t_skip) continue
      a = c[i - 1] - mean; b = c[i] - mean
      if (a < 0 && b >= 0) { k++; tz[k] = t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a) }
      if ((b < 0 ? -b : b) > amp) amp = (b < 0 ? -b : b)
    }
    printf "C_L after t = %.1f: mean %.4f, amplitude %.4f, %d upward zero crossings\n", t_skip, mean, amp, k
    if (amp < 0.02 || k < 3) {
      printf "FAIL: no periodic shedding yet (amplitude %.4f, %d crossings); run longer (STEPS) or lower T_SKIP\n", amp, k
      exit 1
    }
    T = (tz[k] - tz[1]) / (k - 1)
    st = 1.0 / T
    dev = st - st_ref; if (dev < 0) dev = -dev
    printf "period T = %.4f D/U over %d cycles: St = %.4f (reference %.3f +- %.3f; Williamson 1996, Roshko 0.167)\n", T, k - 1, st, st_ref, tol
    if (dev <= tol) { print "PASS" } else { print "FAIL"; exit 1 }
  }' "$loads"

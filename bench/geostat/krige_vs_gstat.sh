#!/usr/bin/env bash
# Issue 11: the whole `gmi geostat krige` command against gstat's krige() call on the same case.
#   bash bench/geostat/krige_vs_gstat.sh [path/to/gmi] [runs]
# Needs R with gstat (Debian: apt-get install r-cran-gstat; not a gmi dependency) and, for CPU
# times of the command, perf (else /usr/bin/time, 10 ms resolution). Not part of make test.
#
# The case (fixed seed): N = 60 samples in [0,1]^2 of sin(3x)cos(2y) + 0.5x - 0.3y + N(0, 0.02^2),
# 10,000 queries uniform in [-0.05, 1.05]^2. The variogram is gmi's fit with p = 1.5 (stable,
# gstat's "Exc" with kappa 1.5); gstat gets those theta.
#  - gstat: krige(value ~ c1 + c2, ~c1 + c2, points, queries, model) (universal kriging, linear
#    drift, global neighbourhood), system.time around that call only.
#  - gmi, same work:   gmi geostat krige points.csv --query query.csv --universal --p 1.5 --theta ..
#  - gmi, default use: gmi geostat krige points.csv --query query.csv --p 1.5 (reads, fits the
#    trend and the variogram, two-step kriging), the whole process.
# Each time is the median of `runs` (default 5). CPU = user + system; "elapsed" is wall time, which
# on a loaded machine says more about the load than about the program.
set -euo pipefail
gmi=${1:-build/dev/apps/gmi/gmi}
runs=${2:-5}
[ -x "$gmi" ] || { echo "no gmi executable at $gmi" >&2; exit 1; }
gmi=$(cd "$(dirname "$gmi")" && pwd)/$(basename "$gmi")
command -v Rscript >/dev/null || { echo "Rscript not found (apt-get install r-cran-gstat)" >&2; exit 1; }
Rscript -e 'suppressMessages(library(gstat))' 2>/dev/null ||
  { echo "R package gstat not found (apt-get install r-cran-gstat)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

Rscript - <<'EOF'
set.seed(11)
n <- 60; m <- 10000
x <- runif(n); y <- runif(n)
v <- sin(3 * x) * cos(2 * y) + 0.5 * x - 0.3 * y + rnorm(n, 0, 0.02)
put <- function(df, f) {
  con <- file(f, "w")
  writeLines(paste(names(df), collapse = ","), con)
  writeLines(do.call(paste, c(lapply(df, function(c) sprintf("%.17g", c)), sep = ",")), con)
  close(con)
}
put(data.frame(c1 = x, c2 = y, value = v), "points.csv")
put(data.frame(c1 = runif(m, -0.05, 1.05), c2 = runif(m, -0.05, 1.05)), "query.csv")
EOF

# theta from gmi's fit: "model,p,theta0,theta1,theta2,cressie_objective" then one row.
theta=$("$gmi" geostat fit points.csv --p 1.5 | awk -F, 'NR == 2 { print $3 "," $4 "," $5 }')
echo "case: N = 60, D = 2, 10000 queries; model Stb1.5 (gstat Exc kappa 1.5), theta $theta"

# gstat: CPU and elapsed of the krige() call, median of the runs; its predictions for the check.
THETA=$theta RUNS=$runs Rscript - <<'EOF'
suppressMessages({library(sp); library(gstat)})
th <- as.numeric(strsplit(Sys.getenv("THETA"), ",")[[1]])
runs <- as.integer(Sys.getenv("RUNS"))
p <- read.csv("points.csv"); q <- read.csv("query.csv")
m <- vgm(psill = th[2], model = "Exc", range = th[3], nugget = th[1], kappa = 1.5)
t <- t(sapply(seq_len(runs), function(i) {
  s <- system.time(k <<- krige(value ~ c1 + c2, ~c1 + c2, p, q, model = m, debug.level = 0))
  c(s[["user.self"]] + s[["sys.self"]], s[["elapsed"]])
}))
writeLines(sprintf("%.17g,%.17g", k$var1.pred, k$var1.var), "gstat.csv")
cat(sprintf("%.1f %.1f\n", 1000 * median(t[, 1]), 1000 * median(t[, 2])), file = "gstat.ms")
EOF
read -r gstat_cpu gstat_wall <gstat.ms

# One run of a gmi command: prints "cpu_ms wall_ms" (CPU from perf's task-clock when perf works).
have_perf=0
perf stat -x, -e task-clock true 2>/dev/null >/dev/null && have_perf=1
time_once() {
  local t0 t1 cpu
  if [ $have_perf = 1 ]; then
    perf stat -x, -e task-clock -o perf.txt -- "$@" >out.csv 2>/dev/null
    cpu=$(awk -F, '/task-clock/ { print $1 }' perf.txt)
  else
    /usr/bin/time -f "%U %S" -o time.txt "$@" >out.csv 2>/dev/null
    cpu=$(awk '{ print 1000 * ($1 + $2) }' time.txt)
  fi
  # Elapsed from a second, bare run (perf's own start would count otherwise).
  t0=$(date +%s%N)
  "$@" >out.csv 2>/dev/null
  t1=$(date +%s%N)
  echo "$cpu $(( (t1 - t0) / 1000 ))"
}
median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
measure() {  # label, command...: prints the medians and keeps the last output in out.csv
  local label=$1; shift
  "$@" >/dev/null 2>&1  # warm the page cache
  for _ in $(seq "$runs"); do time_once "$@"; done >runs.txt
  local cpu wall
  cpu=$(awk '{ print $1 }' runs.txt | median)
  wall=$(awk '{ print $2 / 1000 }' runs.txt | median)
  printf '%-44s CPU %7.1f ms  elapsed %7.1f ms   gstat/gmi: CPU %5.1fx  elapsed %5.1fx\n' \
    "$label" "$cpu" "$wall" "$(echo "$gstat_cpu / $cpu" | bc -l)" "$(echo "$gstat_wall / $wall" | bc -l)"
}

printf '%-44s CPU %7.1f ms  elapsed %7.1f ms\n' "gstat krige() (universal, linear drift)" \
  "$gstat_cpu" "$gstat_wall"
measure "gmi geostat krige --universal --theta (same)" \
  "$gmi" geostat krige points.csv --query query.csv --universal --p 1.5 --theta "$theta"
# The same numbers as gstat's? Largest differences of prediction and variance.
paste -d, <(tail -n +2 out.csv) gstat.csv | awk -F, '
  { d = $4 - $(NF - 1); if (d < 0) d = -d; if (d > dp) dp = d; e = $5 - $NF; if (e < 0) e = -e; if (e > dv) dv = e }
  END { printf "  largest |gmi - gstat|: prediction %.3g, variance %.3g\n", dp, dv }'
measure "gmi geostat krige --p 1.5 (fit + two-step)" \
  "$gmi" geostat krige points.csv --query query.csv --p 1.5
measure "gmi --version (process start)" "$gmi" --version

#!/usr/bin/env bash
# teamtune's one set-up script: installs missing Debian packages, builds Release, runs.
#
#   ./dev.sh demo          build, then a short tuning run, its validation and its report
#   ./dev.sh test          build, then run the whole test suite (ctest)
#   ./dev.sh test --quick  ... without the tests labelled slow
#   ./dev.sh test --asan   the quick suite built with AddressSanitizer + UBSan (build/asan)
#   ./dev.sh fuzz [SECONDS] every libFuzzer target for SECONDS (default 60) each (build/fuzz)
#   ./dev.sh build         configure and build the release preset only
#   ./dev.sh bench         build, then run `teamtune bench`
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

# Everything teamtune builds and tests with, from Debian.
PACKAGES=(
  cmake ninja-build g++ pkg-config
  libode-dev libeigen3-dev libboost-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libxxhash-dev
  libcairo2-dev
  # teamtune serve: the HTTP server, and zlib for its own gzip
  libcpp-httplib-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsqlite3-dev libsqlitecpp-dev sqlite3 python3-pandas
  libnlopt-cxx-dev libpagmo-dev
  # the cluster executor: Open MPI's library, mpirun, and a one-node Slurm cluster
  # (with munge, and ss of iproute2 in its start script) for its tests
  libopenmpi-dev openmpi-bin slurm-wlm munge iproute2
  # reports/: node runs npm ci (the pinned Vega packages the report inlines) and the
  # browser tests, which drive Debian's chromium headless
  nodejs chromium
)

# ./dev.sh fuzz only: clang and its libFuzzer runtime
FUZZ_PACKAGES=(clang libclang-rt-14-dev)

usage() {
  sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

install_packages() {
  local missing=()
  for package in "${PACKAGES[@]}" "$@"; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$package")
    fi
  done
  # Debian's nodejs comes without npm (its own package); a nodejs that brings npm along
  # (as NodeSource's does) conflicts with Debian's npm, so it is asked for only when absent
  command -v npm >/dev/null 2>&1 || missing+=(npm)
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "dev.sh: missing Debian packages; install them with:" >&2
    echo "  sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 2
  fi
  echo "dev.sh: installing ${missing[*]}" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
}

build() {
  install_packages
  cmake --preset release >/dev/null
  cmake --build --preset release
}

TEAMTUNE=build/release/app/teamtune

# Each fuzz target for $seconds, its corpus in build/fuzz/corpus/NAME (kept between runs)
# seeded from tests/corpus/files and the real files; a crash leaves its input in
# build/fuzz/crashes and makes this fail. Prints each target's executions.
run_fuzz_targets() {
  local failed=0
  declare -A seeds=(
    [match_config]="tests/corpus/files/config"
    [weights]="tests/corpus/files/weights evaluator/data/default_weights.json"
    [run_config]="tests/corpus/files/run_config"
    [match_record]="tests/corpus/files/record"
    [approach_policy]="tests/corpus/files/policy tests/corpus/files/learning"
    [worker_line]="tests/corpus/files/worker"
    [flags]="tests/corpus/files/flags"
  )
  mkdir -p build/fuzz/crashes
  for target in build/fuzz/tests/fuzz/*_fuzz; do
    local name
    name=$(basename "$target" _fuzz)
    local corpus=build/fuzz/corpus/$name
    mkdir -p "$corpus"
    for seed in ${seeds[$name]}; do
      if [ -d "$seed" ]; then cp -n "$seed"/* "$corpus"/; else cp -n "$seed" "$corpus"/; fi
    done
    echo "== $name: ${seconds} s =="
    if ! "$target" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
        -artifact_prefix="build/fuzz/crashes/$name-" "$corpus" 2> "build/fuzz/$name.log"; then
      failed=1
      echo "$name: FAILED, input in build/fuzz/crashes/ (log build/fuzz/$name.log)"
    fi
    grep -E "^(Done|stat::number_of_executed_units|#[0-9]+ +DONE)" "build/fuzz/$name.log" | tail -2 || true
  done
  return $failed
}

case "${1:-}" in
  demo)
    build
    # the overnight job in miniature: a short tuning run into ./teamtune.db (a new run
    # each time), held-out validation of the best and the default weights, the report
    run="demo-$(date +%Y%m%d-%H%M%S)"
    mkdir -p demo
    echo
    echo "== teamtune tune: 20 trials of 16 matches (2 x 2 min) against chaser, run '$run' in ./teamtune.db =="
    "$TEAMTUNE" tune --db teamtune.db --run "$run" --max-evals 20 --matches 16 --half-seconds 120 \
      --opponents chaser --situations ours_midfield,ours_attack \
      --goals possession,free_pass_partners,space_around_ball_holder --validation-matches 50 | tee demo/tune.log
    echo
    echo "== the best weights: demo/best.json =="
    "$TEAMTUNE" best --db teamtune.db --run "$run" -o demo/best.json
    echo
    echo "== the report: demo/report.html =="
    "$TEAMTUNE" report --db teamtune.db --run "$run" -o demo/report.html
    echo
    echo "== held-out: the best trial against the default weights, paired by match =="
    grep -E "^(held-out '|best - default)" demo/tune.log
    echo
    echo "== to look at it live in a browser (the runs, each run's report, its trials; read-only) =="
    echo "  $TEAMTUNE serve --db teamtune.db      # then open http://127.0.0.1:8080/"
    ;;
  test)
    if [ "${2:-}" = "--asan" ]; then
      install_packages
      cmake --preset asan >/dev/null
      cmake --build --preset asan
      ctest --preset asan
      exit
    fi
    build
    if [ "${2:-}" = "--quick" ]; then
      ctest --preset quick
    else
      ctest --preset release
    fi
    ;;
  fuzz)
    seconds=${2:-60}
    case "$seconds" in
      ''|*[!0-9]*) echo "dev.sh fuzz: SECONDS = '$seconds': a whole number of seconds per target" >&2; exit 2 ;;
    esac
    install_packages "${FUZZ_PACKAGES[@]}"
    cmake --preset fuzz >/dev/null
    cmake --build --preset fuzz --target fuzz_targets
    run_fuzz_targets
    ;;
  build) build ;;
  bench)
    build
    "$TEAMTUNE" bench
    ;;
  -h|--help|help) usage ;;
  *)
    usage >&2
    exit 2
    ;;
esac

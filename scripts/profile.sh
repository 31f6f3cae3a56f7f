#!/usr/bin/env bash
# Profiles one `pgs` run: builds `pgs` with frame pointers (its own target directory, so the
# normal build is untouched), records it with `perf record -g` at 99 samples a second, and
# writes how its samples divide between convolutions, environments, the other network work and
# bookkeeping (scripts/perf_shares.py).
#
#   scripts/profile.sh PROFILE_DIR reproduce prf --quick --out /tmp/prf --no-tui
#
# writes PROFILE_DIR/perf.data, PROFILE_DIR/shares.txt and PROFILE_DIR/time.txt (the run's
# `/usr/bin/time -v`). Needs `perf` (Debian: linux-perf) and permission to record.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 PROFILE_DIR PGS_ARGUMENTS..." >&2
  exit 2
fi
profile_dir=$1
shift
here=$(cd "$(dirname "$0")/.." && pwd)
target=${PGS_PROFILE_TARGET:-$here/target/frame-pointers}
RUSTFLAGS="-C force-frame-pointers=yes" CARGO_TARGET_DIR=$target \
  cargo build --release --locked --bin pgs --manifest-path "$here/Cargo.toml"
mkdir -p "$profile_dir"
/usr/bin/time -v -o "$profile_dir/time.txt" \
  perf record -F 99 -g -o "$profile_dir/perf.data" -- "$target/release/pgs" "$@"
perf script -i "$profile_dir/perf.data" -F comm,tid,ip,sym 2>/dev/null \
  | python3 "$here/scripts/perf_shares.py" | tee "$profile_dir/shares.txt"

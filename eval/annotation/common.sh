# Sourced by run.sh and propagate.sh: strict mode, BUILD (the first argument, default build), the
# repository ROOT, sydney.md2's and faerie.md2's paths and a temporary folder $tmp removed on exit.
set -euo pipefail
BUILD=${1:-build}
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
SYDNEY=/usr/share/assimp/models/MD2/sydney.md2
FAERIE=/usr/share/assimp/models/MD2/faerie.md2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
: > "$tmp/errors"; : > "$tmp/count"
# record SET_INDEX LABEL COMMAND...: runs an annotate command that prints error_cm per keypoint;
# its errors go to $tmp/errors ("SET KEYPOINT CM"), "SET ok" or "SET refused" to $tmp/count, and a
# refusal's last line to stderr after LABEL.
record() {
  local set=$1 label=$2 out
  shift 2
  if out=$("$@" 2>&1); then
    echo "$out" | awk -v s="$set" '$0 ~ /error_cm/ {print s, $1, $NF}' >> "$tmp/errors"
    echo "$set ok" >> "$tmp/count"
  else
    echo "$set refused" >> "$tmp/count"
    echo "refused: $label: $(echo "$out" | tail -1 | sed 's/.*cannot \(propagate the annotation\|annotate as a humanoid\): //')" >&2
  fi
}

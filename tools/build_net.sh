#!/usr/bin/env bash
# Regenerates sumo_nets/two_lane/two_lane.net.xml from its plain-XML sources
# with netconvert.
#   tools/build_net.sh           rebuild the committed net in place
#   tools/build_net.sh --check   build into a temporary file and fail (exit 1)
#                                when it differs from the committed net
# netconvert's leading comment holds a time stamp and file paths; it is left out
# of the comparison.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
net_dir="$root/sumo_nets/two_lane"
committed="$net_dir/two_lane.net.xml"

build() {  # $1: output file
  (cd "$net_dir" && netconvert --node-files two_lane.nod.xml --edge-files two_lane.edg.xml \
      --output-file "$1" --xml-validation never --no-turnarounds true --offset.disable-normalization true \
      --no-warnings true >/dev/null)
}
strip_header() { sed -n '/^<net /,$p' "$1"; }

case "${1:-}" in
  --check)
    tmp=$(mktemp --suffix=.net.xml); trap 'rm -f "$tmp"' EXIT
    build "$tmp"
    if ! diff <(strip_header "$committed") <(strip_header "$tmp") >/dev/null; then
      echo "build_net: $committed differs from a fresh netconvert build; run tools/build_net.sh and commit the result" >&2
      diff <(strip_header "$committed") <(strip_header "$tmp") | head -20 >&2
      exit 1
    fi
    echo "build_net: committed net matches a fresh build" ;;
  "")
    tmp="$committed.tmp"; build "$tmp"; mv "$tmp" "$committed"
    echo "build_net: wrote $committed" ;;
  *) echo "usage: tools/build_net.sh [--check]" >&2; exit 2 ;;
esac

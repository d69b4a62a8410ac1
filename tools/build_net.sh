#!/usr/bin/env bash
# Regenerates the committed nets from their plain-XML sources with netconvert:
# sumo_nets/two_lane/two_lane.net.xml (1.5 km) and
# sumo_nets/two_lane_5km/two_lane_5km.net.xml (5 km), each NAME/NAME.net.xml
# from NAME/NAME.nod.xml and NAME/NAME.edg.xml.
#   tools/build_net.sh           rebuild the committed nets in place
#   tools/build_net.sh --check   build into temporary files and fail (exit 1)
#                                when one differs from its committed net
# netconvert's leading comment holds a time stamp and file paths; it is left out
# of the comparison.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
nets=(two_lane two_lane_5km)

build() {  # $1: net name, $2: output file
  (cd "$root/sumo_nets/$1" && netconvert --node-files "$1.nod.xml" --edge-files "$1.edg.xml" \
      --output-file "$2" --xml-validation never --no-turnarounds true --offset.disable-normalization true \
      --no-warnings true >/dev/null)
}
strip_header() { sed -n '/^<net /,$p' "$1"; }

case "${1:-}" in
  --check)
    tmp=$(mktemp --suffix=.net.xml); trap 'rm -f "$tmp"' EXIT
    for net in "${nets[@]}"; do
      committed="$root/sumo_nets/$net/$net.net.xml"
      build "$net" "$tmp"
      if ! diff <(strip_header "$committed") <(strip_header "$tmp") >/dev/null; then
        echo "build_net: $committed differs from a fresh netconvert build; run tools/build_net.sh and commit the result" >&2
        diff <(strip_header "$committed") <(strip_header "$tmp") | head -20 >&2
        exit 1
      fi
    done
    echo "build_net: committed nets match a fresh build (${nets[*]})" ;;
  "")
    for net in "${nets[@]}"; do
      committed="$root/sumo_nets/$net/$net.net.xml"
      build "$net" "$committed.tmp"; mv "$committed.tmp" "$committed"
      echo "build_net: wrote $committed"
    done ;;
  *) echo "usage: tools/build_net.sh [--check]" >&2; exit 2 ;;
esac

#!/usr/bin/env bash
# Regenerates the sample bags in bags/: the fixed and oscillatory tests of Models A and B on
# the virtual bench at the default frequency, 12 steady cycles each (a few seconds), as the
# main job records them, without the graph's housekeeping topics (tools/strip_bag.py).
# Replaces the bags that are there.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="$(mktemp -d)"
if ! "$root/tools/bifr" experiments --cycles 12 -o "$work/series"; then
  echo "the series failed; its bags and logs are kept in $work/series" >&2
  exit 1
fi
source "$root/tools/env.sh"
for bag in "$work"/series/bags/*; do
  # /rosout and /parameter_events name this machine's paths: not in shared sample bags.
  python "$root/tools/strip_bag.py" "$bag"
  rm -rf "$root/bags/$(basename "$bag")"
  cp -r "$bag" "$root/bags/"
done
# The series' report stays behind: drop the link to it from the table.
grep -v 'report/report.html' "$work/series/results.md" > "$root/bags/results.md"
rm -rf "$work"
echo "sample bags written to $root/bags"

#!/usr/bin/env bash
# Opens DIR/index.html written by `fxr stages ... -o DIR` in headless Chromium and saves a
# screenshot of the whole page, for a person to check that each image shows what its sentence
# says; also checks, from the DOM Chromium built, that all ten stage images loaded.
#   scripts/check_stages_chromium.sh DIR [SCREENSHOT.png]     (default DIR/screenshot.png)
# Needs Debian's `chromium`; exits 77 (skipped) without it.
set -euo pipefail
dir=${1:?usage: check_stages_chromium.sh DIR [SCREENSHOT.png]}
shot=${2:-$dir/screenshot.png}
browser=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
if [ -z "$browser" ]; then
  echo "check_stages_chromium: no chromium found; skipped" >&2
  exit 77
fi
index="$(realpath -m "$dir")/index.html"
[ -f "$index" ] || { echo "check_stages_chromium: $index missing" >&2; exit 1; }
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
flags=(--headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$profile" --allow-file-access-from-files)
expected=$(grep -c '<figure' "$index")
rm -f "$shot"
# Two figures (540 px) a row at 1200 px, about 660 px a row.
"$browser" "${flags[@]}" --window-size=1200,$(( 200 + (expected + 1) / 2 * 660 )) --screenshot="$(realpath -m "$shot")" "file://$index" > /dev/null 2>&1
[ -s "$shot" ] || { echo "check_stages_chromium: no screenshot written" >&2; exit 1; }
probe="$(realpath "$dir")/.index_probe.html"
sed 's#</body>#<script>window.onload=function(){var i=document.images,n=0,bad=[];for(var k=0;k<i.length;k++){if(i[k].complete\&\&i[k].naturalWidth>0)n++;else bad.push(i[k].getAttribute("src"));}document.title="LOADED "+n+" OF "+i.length+" "+bad.join(",");};</script></body>#' "$index" > "$probe"
dom=$("$browser" "${flags[@]}" --virtual-time-budget=10000 --dump-dom "file://$probe" 2> /dev/null)
rm -f "$probe"
title=$(sed -n 's/.*<title>\(LOADED [^<]*\)<\/title>.*/\1/p' <<<"$dom")
echo "check_stages_chromium: $title (expected $expected); screenshot $shot"
[ "$title" = "LOADED $expected OF $expected " ] && [ "$expected" = 10 ]

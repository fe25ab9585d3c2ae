#!/usr/bin/env bash
# A screenshot of the rerun viewer (the layout every recording carries) on a recording, with no
# display: the viewer runs headless on Mesa's software Vulkan (lavapipe) and is asked for the
# screenshot over gRPC once the file has loaded. The viewer follows the data's end, so a recording
# made with `vfbench trial ... --rrd-until-s T` is shown at T.
#   bash scripts/screenshot.sh FILE.rrd OUT.png [SECONDS_TO_LOAD (default 40)] [WIDTHxHEIGHT]
# Needs: apt-get install mesa-vulkan-drivers; pip install rerun-sdk==0.36.3 (the viewer and the
# Python client of the same version as the SDK that wrote the file).
set -euo pipefail
rrd="$1"; out="$2"; wait_s="${3:-40}"; size="${4:-1600x1000}"
[ -f "$rrd" ] || { echo "screenshot.sh: no recording at $rrd" >&2; exit 1; }
command -v rerun >/dev/null || { echo "screenshot.sh: rerun not found (pip install rerun-sdk==0.36.3)" >&2; exit 1; }
icd=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
[ -f "$icd" ] || { echo "screenshot.sh: $icd missing (apt-get install mesa-vulkan-drivers)" >&2; exit 1; }
port=$((20000 + RANDOM % 20000))
VK_ICD_FILENAMES="$icd" rerun --headless --window-size "$size" --port "$port" "$rrd" >"$out.log" 2>&1 &
viewer=$!
trap 'kill "$viewer" 2>/dev/null || true' EXIT
sleep "$wait_s"
python3 - "$port" "$out" <<'PY'
import sys
from rerun.experimental import ViewerClient
ViewerClient(f"rerun+http://127.0.0.1:{sys.argv[1]}/proxy").save_screenshot(sys.argv[2])
PY
rm -f "$out.log"
echo "wrote $out"

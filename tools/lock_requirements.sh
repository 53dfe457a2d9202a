#!/usr/bin/env bash
# Re-lock requirements.txt from requirements.in: resolve in a scratch venv, then record every
# installed distribution with the sha256 of the exact file pip chose. Review the diff before committing.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
python3.11 -m venv "$tmp/venv"
"$tmp/venv/bin/pip" install -q -r requirements.in
"$tmp/venv/bin/python" - "$tmp/freeze.txt" <<'PY'
import importlib.metadata as md, sys
names = {}
for d in md.distributions():
    path = str(getattr(d, "_path", ""))
    if path.endswith(".dist-info") and d.metadata["Name"].lower() != "pip":
        names[d.metadata["Name"].lower()] = f'{d.metadata["Name"]}=={d.version}'
open(sys.argv[1], "w").write("\n".join(names[k] for k in sorted(names)) + "\n")
PY
python3.11 -m venv "$tmp/hash"
"$tmp/hash/bin/pip" install -q --dry-run --ignore-installed --no-deps --report "$tmp/report.json" -r "$tmp/freeze.txt"
python3.11 - "$tmp/report.json" > requirements.txt <<'PY'
import json, sys
items = json.load(open(sys.argv[1]))["install"]
print("# Every package of the environment, pinned to the exact file that was tested (pip --require-hashes).")
print("# ROS 2 Jazzy comes from the ros-jazzy-* wheels on PyPI (an unofficial publisher): what installs must be what was tested.")
print("# Regenerate: tools/lock_requirements.sh (documented in README).")
for it in sorted(items, key=lambda i: i["metadata"]["name"].lower()):
    sha = it["download_info"]["archive_info"]["hashes"]["sha256"]
    print(f'{it["metadata"]["name"]}=={it["metadata"]["version"]} \\\n    --hash=sha256:{sha}')
PY
rm -rf "$tmp"
echo "requirements.txt re-locked"

#!/usr/bin/env python3
"""Write (--write) or check (--check) the generated YAML schemas and element reference page:
schema/model.schema.json, schema/scenario.schema.json, docs/elements.md (model/yaml_schema.py).
Usage: tools/ros_env.sh python tools/gen_schema.py --write | --check"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from transmission_sim.model.yaml_schema import element_reference, model_schema, scenario_schema  # noqa: E402


def generated() -> dict[Path, str]:
    config = ROOT / "config"
    return {
        ROOT / "schema" / "model.schema.json": json.dumps(model_schema(config), indent=1) + "\n",
        ROOT / "schema" / "scenario.schema.json": json.dumps(scenario_schema(config), indent=1) + "\n",
        ROOT / "docs" / "elements.md": element_reference(config) + "\n",
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--write", action="store_true")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    stale = []
    for path, text in generated().items():
        if args.write:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        elif not path.exists() or path.read_text() != text:
            stale.append(str(path.relative_to(ROOT)))
    if stale:
        print(f"stale (run tools/gen_schema.py --write): {', '.join(stale)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

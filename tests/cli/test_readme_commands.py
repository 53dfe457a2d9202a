"""The README's command block is what the parsers accept (issue 12): it is generated from them
(tools/gen_readme_commands.py), so every subcommand and option is in it, and each option has help."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from transmission_sim.cli import build_parser

ROOT = Path(__file__).resolve().parents[2]


def test_the_readme_command_block_is_the_generated_one():
    sys.path.insert(0, str(ROOT / "tools"))
    from gen_readme_commands import generated

    assert (ROOT / "README.md").read_text(encoding="utf-8") == generated(), (
        "README.md's command block is stale: run tools/gen_readme_commands.py --write")


def test_every_subcommand_and_option_is_in_the_block_with_help():
    sys.path.insert(0, str(ROOT / "tools"))
    from gen_readme_commands import block

    text = block()
    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    for name, parser in sub.choices.items():
        assert f"transmission-sim {name} " in text or text.count(f"transmission-sim {name}\n"), name
        for action in parser._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            assert action.help, f"{name} {action.option_strings or action.dest}: no help text"
            for flag in (o for o in action.option_strings if o.startswith("--")):
                assert flag in text or any(len(o) > len(flag) for o in action.option_strings), f"{name} {flag}"

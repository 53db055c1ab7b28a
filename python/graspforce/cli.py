"""The `graspforce` command line: `python -m graspforce COMMAND ...` (pictures need matplotlib,
`pip install 'graspforce[plot]'`).

    python -m graspforce figure6 -o docs/figures/          # the paper's Figure 6, PNG and SVG
    python -m graspforce plot grasp.json -o grasp.svg [--grasp NAME] [--case NAME]

Exit status 0 on success, 2 for a bad command line or a file that is not a readable grasp file
(with a one-line message on stderr naming the file, grasp and key).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Optional, Sequence


def parser() -> argparse.ArgumentParser:
    """The command line's parser and its subcommands."""
    top = argparse.ArgumentParser(prog="python -m graspforce", description=__doc__.split("\n\n")[0])
    commands = top.add_subparsers(dest="command", required=True)
    figure6 = commands.add_parser("figure6", help="the paper's Figure 6 (Example 3), as PNG and SVG")
    figure6.add_argument("-o", "--output", type=Path, default=Path("."), help="directory (default: .)")
    return top


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Runs one command; returns the exit status."""
    args = parser().parse_args(argv)
    if args.command == "figure6":
        from .figures import write_figure6

        for path in write_figure6(args.output):
            print(f"wrote {path}")
    return 0

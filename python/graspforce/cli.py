"""The `graspforce` command line: `python -m graspforce COMMAND ...` (pictures need matplotlib,
`pip install 'graspforce[plot]'`).

    python -m graspforce figure6 -o docs/figures/          # the paper's Figure 6, PNG and SVG
    python -m graspforce plot grasp.json -o grasp.svg [--grasp NAME] [--case NAME]

Exit status 0 on success, 2 for a bad command line or a file that is not a readable grasp file
(with a one-line message on stderr naming the file, grasp and key), 1 without matplotlib.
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
    plot = commands.add_parser("plot", help="draw one grasp of a grasp file (docs/grasp-format.md) and one case")
    plot.add_argument("file", type=Path, help="a grasp file")
    plot.add_argument("-o", "--output", type=Path, required=True, help="the image (.svg, .png or .pdf)")
    plot.add_argument("--grasp", help="the grasp's name (default: the file's first)")
    plot.add_argument("--case", help="the case's name (default: the grasp's first)")
    return top


def plot(args: argparse.Namespace) -> int:
    """Reads the file, picks the grasp and case, draws them; a bad file or name exits 2."""
    from .drawing import plot as draw
    from .grasps import load

    try:
        grasps = load(args.file)
        grasp = grasps[0] if args.grasp is None else next((g for g in grasps if g.name == args.grasp), None)
        if grasp is None:
            raise ValueError(f"no grasp {args.grasp!r} (grasps: {', '.join(g.name for g in grasps)})")
        case = grasp.cases[0] if args.case is None else grasp.case(args.case)
    except (OSError, ValueError, KeyError) as error:
        message = error.args[0] if isinstance(error, KeyError) else error
        print(f"graspforce plot: {args.file}: {message}", file=sys.stderr)
        return 2
    draw(grasp, case, args.output)
    print(f"wrote {args.output} ({grasp.name}/{case.name})")
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Runs one command; returns the exit status (1 when matplotlib is missing)."""
    args = parser().parse_args(argv)
    try:
        if args.command == "figure6":
            from .figures import write_figure6

            for path in write_figure6(args.output):
                print(f"wrote {path}")
            return 0
        return plot(args)
    except ImportError as error:
        print(f"graspforce {args.command}: {error}", file=sys.stderr)
        return 1

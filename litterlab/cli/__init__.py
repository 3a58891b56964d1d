"""The ``litterlab`` command line: one module per subcommand, its parser beside its handler.

Each module (:mod:`.episode`, :mod:`.map`, :mod:`.compare`, :mod:`.figures`, :mod:`.dataset`,
:mod:`.train`, :mod:`.sweep`, :mod:`.calibrate`, :mod:`.infer_t`) has ``add(subparsers)``, which builds its
parser, and ``run(args) -> int``, its handler; choices come from the package's constants.
Bad input exits with status 2 and one line on stderr naming the problem, never a traceback.
Start-up stays light: the handlers import what they need, so ``litterlab --help`` and
model-mode commands import neither torch nor open3d.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Any

from .._version import __version__
from . import calibrate, compare, dataset, episode, figures, infer_t, map, sweep, train
from ._common import Parser

#: The subcommands, in the order ``litterlab --help`` lists them.
COMMANDS = (episode, map, compare, figures, dataset, train, sweep, calibrate, infer_t)


def parser() -> Parser:
    """The whole command line's parser."""
    p = Parser(prog="litterlab", description="Active mapping of underwater litter with camera-sonar fusion.")
    p.add_argument("--version", action="version", version=f"litterlab {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for command in COMMANDS:
        command.add(_Described(sub))
    return p


class _Described:
    """The subcommands' ``add_parser``, which also makes a subcommand's one-line help the
    description its own ``litterlab CMD --help`` opens with."""

    def __init__(self, sub: Any) -> None:
        self._sub = sub

    def add_parser(self, name: str, *, help: str, **kw: Any) -> Parser:
        kw.setdefault("description", f"{help[0].upper()}{help[1:]}.")
        p = self._sub.add_parser(name, help=help, **kw)
        p.set_defaults(parser_=p)  # main names the option in a library's error (Parser.as_option)
        return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``litterlab ARGS``; the exit status (2 for bad input, with one line on stderr)."""
    args = parser().parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as e:
        print(f"litterlab: error: {args.parser_.as_option(str(e), args)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("litterlab: interrupted", file=sys.stderr)
        return 130

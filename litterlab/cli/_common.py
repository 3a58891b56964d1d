"""What the subcommands share: the one-line-error parser and readers of comma-separated values."""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path
from typing import Any


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line and exit status 2."""

    def error(self, message: str):
        self.exit(2, f"litterlab: error: {message} (see '{self.prog} --help')\n")

    def as_option(self, message: str, args: argparse.Namespace) -> str:
        """``message`` naming the option where it names a parameter the user set through one.

        The library's checks name their parameters (``max_distance must be in [0, 1e+06]``);
        where that parameter is an option of this parser that ``args`` gives a value of its own,
        the line names the option as the user typed it (``--max-distance must be in ...``), so
        each range stays written once. An option left at its default is not what was refused.
        """
        head = re.match(r"[a-z][a-z0-9_]*(?=[ \[])", message)
        option = None if head is None else self.option_of(head.group())
        if head is None or option is None or not self.was_set(args, head.group()):
            return message
        return option + message[head.end() :]

    def was_set(self, args: argparse.Namespace, dest: str) -> bool:
        """Whether ``args`` holds a value of the user's own for ``dest`` (not its default)."""
        return getattr(args, dest) != self.get_default(dest)

    def option_of(self, dest: str) -> str | None:
        """The option (``--max-distance``) that sets ``dest`` (``max_distance``), if one does."""
        return next((a.option_strings[-1] for a in self._actions if a.dest == dest and a.option_strings), None)


def json_line(obj: Any) -> str:
    """``obj`` as strict JSON on one line: a non-finite number (a search that never finished
    has an infinite median) is ``null``, as in the episode's own JSON, never ``Infinity``."""

    def strict(x: Any) -> Any:
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: strict(v) for k, v in x.items()}
        if isinstance(x, list | tuple):
            return [strict(v) for v in x]
        return x

    return json.dumps(strict(obj), allow_nan=False)


def floats(text: str, n: int, what: str) -> tuple[float, ...]:
    """``n`` comma-separated finite numbers, or an argparse error naming ``what``."""
    try:
        vals = tuple(float(t) for t in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what} must be {n} comma-separated numbers, got {text!r}") from None
    if len(vals) != n or not all(math.isfinite(x) for x in vals):
        raise argparse.ArgumentTypeError(f"{what} must be {n} comma-separated finite numbers, got {text!r}")
    return vals


def probability(text: str) -> float:
    """A probability strictly inside (0, 1), or an argparse error."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number in (0, 1), got {text!r}") from None
    if not 0.0 < x < 1.0:  # nan fails this too
        raise argparse.ArgumentTypeError(f"must be in (0, 1), got {text}")
    return x


def bounds(text: str) -> tuple[float, float]:
    """``--bounds b_lo,b_hi``."""
    lo, hi = floats(text, 2, "--bounds")
    return lo, hi


def pairs(text: str, conv, form: str) -> dict[str, Any]:
    """``SENSOR=VALUE[,SENSOR=VALUE]`` as ``{sensor: conv(value)}``, or an argparse error showing
    ``form`` (the library checks the names)."""
    out: dict[str, Any] = {}
    for item in (t for t in text.split(",") if t):
        name, eq, value = item.partition("=")
        try:
            out[name.strip()] = conv(value)
        except ValueError:
            eq = ""
        if not eq or not value:
            raise argparse.ArgumentTypeError(f"must be {form}, got {text!r}")
    if not out:
        raise argparse.ArgumentTypeError(f"must be {form}, got {text!r}")
    return out


def rates(text: str) -> dict[str, float]:
    """``--rates sonar=5[,camera=15]``: ``{sensor: Hz}``, or an argparse error (the library checks
    the names and that each rate divides the clock)."""
    return pairs(text, float, "SENSOR=HZ pairs (sonar=5,camera=15)")


def add_rates(p: argparse.ArgumentParser) -> None:
    """``--rates SENSOR=HZ[,...]``: sensors sampled at another rate than the paper's."""
    p.add_argument(
        "--rates",
        type=rates,
        default=None,
        metavar="SENSOR=HZ[,...]",
        help="sample a sensor at another rate, SENSOR=HZ pairs such as sonar=5 (a what-if beyond the paper; a rate "
        "divides the 60 Hz clock; default the paper's, camera 15 Hz, sonar 20 Hz)",
    )


def add_evidence(p: argparse.ArgumentParser, several: bool = False) -> None:
    """``--evidence frame|look``: how eq. (1) counts a sensor's frames; with ``several``, a
    comma-separated list of them (a sweep's axis, checked where the sweep is expanded)."""
    from ..mapping.observe import DEFAULT_EVIDENCE, EVIDENCE

    what = (
        f"{DEFAULT_EVIDENCE} (default, the paper's: every frame independent evidence) or look (a what-if beyond the "
        "paper: a voxel's frames from one range-bearing cell in a row are one look)"
    )
    if several:
        p.add_argument("--evidence", default=DEFAULT_EVIDENCE, help=f"comma-separated: {what}")
    else:
        p.add_argument(
            "--evidence", choices=EVIDENCE, default=DEFAULT_EVIDENCE, help=f"how the map counts frames: {what}"
        )


def add_what_if(p: argparse.ArgumentParser) -> None:
    """``--tables DIR`` and ``--weights SENSOR=PATH.pt``: a what-if detector's tables and network."""
    p.add_argument(
        "--tables",
        metavar="DIR",
        help="run with the sensor tables `litterlab calibrate --out DIR` wrote there (a what-if; a sensor without "
        "tables there keeps the world's)",
    )
    p.add_argument(
        "--weights",
        type=weights,
        default=None,
        metavar="SENSOR=PATH.pt[,...]",
        help="pipeline mode: segment with this detector (`litterlab train --out PATH.pt`) instead of the world's",
    )
    p.add_argument(
        "--temperatures",
        type=temperatures,
        default=None,
        metavar="SENSOR=T[,...]",
        help="run a detector at another T than the world's (a what-if), on its tables rebinned at that T from its "
        "sweep record: --tables DIR's where DIR has one, else the world's (T one of the recorded 1-24)",
    )


def weights(text: str) -> dict[str, str]:
    """``--weights sonar=PATH.pt[,camera=PATH.pt]``: ``{sensor: path}``, or an argparse error."""
    return pairs(text, str, "SENSOR=PATH.pt pairs (sonar=what_if.pt)")


def temperatures(text: str) -> dict[str, float]:
    """``--temperatures sonar=24[,camera=1]``: ``{sensor: T}``, or an argparse error."""
    return pairs(text, float, "SENSOR=T pairs (sonar=24)")


def folder_tables(args: argparse.Namespace) -> tuple[dict[str, Any] | None, dict[str, str]]:
    """``--tables DIR`` and ``--temperatures``: the tables DIR holds for ``--sensors`` under the
    run's rule (``--rule``, else the world's; :func:`~litterlab.mapping.sensor_models.tables_in`)
    and, for a sensor given a T, its tables rebinned at that T from its sweep record (DIR's
    where DIR has one, else the world's: :func:`~litterlab.mapping.calibrate.tables_at`); and
    the file each came from per sensor, which the output names. ``(None, {})`` without either."""
    temps = getattr(args, "temperatures", None) or {}
    if not args.tables and not temps:
        return None, {}
    from ..mapping.calibrate import sweep_path, tables_at
    from ..mapping.sensor_models import tables_file, tables_in
    from ..world.sensors import sensor_names
    from ..world.worlds import get

    rule = args.rule or get(args.world).rule
    names = sensor_names(args.sensors.split(","))
    unused = sorted(set(temps) - set(names))
    if unused:
        raise ValueError(f"--temperatures names {', '.join(unused)}, which this run does not use")
    models: dict[str, Any] = {}
    files: dict[str, str] = {}
    if args.tables:
        models = tables_in(args.tables, names, rule, args.world)
        files = {n: str(tables_file(args.tables, n, rule, args.world)) for n in models}
    for n, t in temps.items():
        mine = args.tables is not None and sweep_path(n, args.world, args.tables).is_file()
        folder = args.tables if mine else None
        try:
            models[n] = tables_at(n, t, rule, args.world, folder=folder)
        except ValueError as e:
            raise ValueError(f"--temperatures {n}={t:g}: {e}") from None
        files[n] = f"{sweep_path(n, args.world, folder)} at T = {t:g}"
    return models, files


def what_if_phrases(
    tables: dict[str, str], weights: dict[str, str] | None, rates: dict[str, float] | None, evidence: str | None = None
) -> str:
    """The what-ifs a run's header names, in one order for every command: ``", sonar tables F,
    sonar detector W, sonar at 5 Hz, one look per cell"`` (empty where the run has none)."""
    out = "".join(f", {n} tables {f}" for n, f in tables.items())
    out += "".join(f", {n} detector {f}" for n, f in (weights or {}).items())
    out += "".join(f", {n} at {hz:g} Hz" for n, hz in (rates or {}).items())
    return out + (", one look per cell" if evidence == "look" else "")


def mismatch_notes(weights: dict[str, str] | None, models: dict[str, Any] | None, sensors: str) -> list[str]:
    """Where ``--weights`` gives a network whose map tables are not the ones calibrated from it:
    one line per such sensor, for stderr. The run goes on (segmenting with a new network on the
    old tables is a what-if too), but the map then weighs each detection by another network's
    rates. ``sensors`` are the run's (``--sensors``); a file that is missing, or a sensor the
    run does not use, is left to the run's own one-line refusal."""
    notes = []
    for n, path in (weights or {}).items():
        if n not in sensors.split(",") or not Path(path).is_file():
            continue
        model = (models or {}).get(n)
        made = None if model is None else model.meta.get("weights")
        if model is None:
            notes.append(
                f"the map weighs the {n} detector {path} by the world's {n} tables, calibrated from the shipped "
                f"network (give --tables DIR from `litterlab calibrate --sensor {n} --weights {path} --out DIR`)"
            )
        elif made is None or not _same_file(made, path):
            notes.append(f"the {n} tables given were calibrated from {made or 'the shipped network'}, not {path}")
    return notes


def _same_file(a: str, b: str) -> bool:
    """Whether paths ``a`` and ``b`` name the same file, or files of the same bytes."""
    pa, pb = Path(a), Path(b)
    if pa.resolve() == pb.resolve():
        return True
    return pa.is_file() and pb.is_file() and pa.read_bytes() == pb.read_bytes()


def csv_list(text: str, conv, what: str) -> list:
    """A comma-separated list, each item read by ``conv``; one clear error naming ``--what``."""
    try:
        return [conv(t) for t in text.split(",") if t != ""]
    except ValueError:
        raise ValueError(f"--{what}: could not read {text!r}") from None


def scene(spec: str):
    """The one scene ``--scene`` names."""
    from ..world.specs import one_scene

    return one_scene(spec)


def add_world(p: argparse.ArgumentParser, default: str | None = None, help_extra: str = "") -> None:
    """``--world paper|seabed`` (:mod:`litterlab.world.worlds`), default the paper's."""
    from ..world.worlds import DEFAULT_WORLD, WORLDS

    default = DEFAULT_WORLD if default is None else default
    p.add_argument(
        "--world", choices=tuple(WORLDS), default=default, help=f"what the sensors meet (default {default}){help_extra}"
    )

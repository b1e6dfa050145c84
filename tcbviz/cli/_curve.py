"""The curve options of ``plot`` and ``export``, defined once, and the curve they describe."""

from __future__ import annotations

import argparse
from typing import Any

from tcbviz.cli._common import _number, _UserError


def add_curve_options(parser: Any) -> None:
    """The dials, rule, ends, speed matching and period that override a key file's."""
    from tcbviz import END_CONDITIONS, RULES

    for name in ("tension", "continuity", "bias"):
        parser.add_argument(
            f"--{name}", type=_number, metavar="VALUE", help=f"{name} at every key, in [-1, 1]"
        )
    parser.add_argument(
        "--rule",
        choices=tuple(RULES),
        help="how uneven key times enter the tangents (default: eberly, the note's eqs 10-11; "
        "span as in VTK, Doom 3 and the LightWave SDK's envelope.c sample; barry-goldman as "
        "in the splines package; "
        "kochanek-bartels: the note's eqs 8-9 in the per-segment reading)",
    )
    parser.add_argument("--ends", choices=END_CONDITIONS, help="end condition (default: natural)")
    parser.add_argument(
        "--match-speed",
        action="store_true",
        default=None,
        help="equalise tangent lengths at every key (eqs 12–13)",
    )
    parser.add_argument(
        "--period",
        type=_number,
        metavar="DURATION",
        help="with --ends closed: how long the loop takes, so the closing time is the first "
        "time plus DURATION (or end the keys with a row that repeats the first point)",
    )


def _curve(args: argparse.Namespace) -> Any:
    """The curve of ``args.keys``: a TCBSpline from key frames, or a HermiteSpline from a key
    table or a glTF file (the rule options then do not apply).

    Raises
    ------
    _UserError
        With the message to print.
    """
    from tcbviz.conformance._identify import IdentifyError
    from tcbviz.conformance._inputs import is_key_table, read_key_table
    from tcbviz.core._hermite_spline import HermiteSpline
    from tcbviz.core._spline import TCBSpline
    from tcbviz.keyfile import KeyFileError, read_keys, spline_keywords

    if is_key_table(args.keys):
        given = [f"--{n.replace('_', '-')}" for n in ("tension", "continuity", "bias", "rule", "match_speed")
                 if getattr(args, n) is not None]  # fmt: skip
        if given or args.period is not None or args.ends not in (None, "closed"):
            options = (
                given
                + (["--period"] if args.period is not None else [])
                + ([f"--ends {args.ends}"] if args.ends not in (None, "closed") else [])
            )
            raise _UserError(
                f"{args.keys}: a key table (or glTF file) holds its tangents; {', '.join(options)} "
                "would change them and do not apply (only --ends closed, for a CSV table)"
            )
        try:
            raw = read_key_table(args.keys, True if args.ends == "closed" else None)
            return HermiteSpline(
                raw.values, raw.times, incoming=raw.incoming, outgoing=raw.outgoing, closed=raw.closed
            )
        except (IdentifyError, ValueError, TypeError) as exc:
            message = str(exc)
            raise _UserError(
                message if message.startswith(str(args.keys)) else f"{args.keys}: {message}"
            ) from None
    try:
        keys = read_keys(args.keys)
    except KeyFileError as exc:
        raise _UserError(str(exc)) from None
    for name in ("tension", "continuity", "bias", "rule", "ends", "match_speed"):
        value = getattr(args, name)
        if value is not None:
            keys[name] = value
    try:
        keys = spline_keywords(keys, args.period, str(args.keys))
        return TCBSpline(keys.pop("points"), keys.pop("times", None), **keys)
    except KeyFileError as exc:
        raise _UserError(str(exc)) from None
    except (ValueError, TypeError) as exc:
        with_period = f" (with --period {args.period!r})" if args.period is not None else ""
        raise _UserError(f"{args.keys}: {exc}{with_period}") from None

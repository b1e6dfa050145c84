"""``tcbviz identify``: which rule, ends and dials reproduce a tool's output."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from tcbviz.cli._common import _error, _times_list


def add_identify(commands: Any) -> None:
    identify = commands.add_parser(
        "identify",
        help="say which TCB rule, ends and dials reproduce a tool's output",
        description="Read a tool's key table (t, x.., in_x.., out_x..: per-key one-sided "
        "velocities) or dense samples of its curve (t, x.. with a 'key' column or --key-times) "
        "and say which of the four rules for uneven times, with or without eqs (12)-(13), and "
        "which tension, continuity and bias per key reproduce it, or that none does.",
    )
    identify.add_argument(
        "input", type=Path, metavar="FILE", help="a .csv or .json key table, or .csv samples"
    )
    identify.add_argument(
        "--key-times",
        type=_times_list,
        metavar="T0,T1,...",
        help="the key times of samples (each must be a sample time), instead of a 'key' column",
    )
    identify.add_argument(
        "--closed",
        action="store_true",
        help="the samples are of a closed curve: the last key time is the return to the first key",
    )
    identify.add_argument(
        "--assume",
        action="append",
        metavar="WHAT",
        help="an assumption that fixes the dials: global (one tension, continuity, bias for "
        "every key, as VTK has) or NAME=VALUE (e.g. continuity=0); 1-D input needs one; may repeat",
    )
    identify.add_argument("--json", action="store_true", help="print the verdict and every candidate as JSON")


def _identify(args: argparse.Namespace) -> int:
    import json

    from tcbviz.conformance._identify import IdentifyError, identify
    from tcbviz.conformance._inputs import read_input

    try:
        keys = read_input(args.input, args.key_times, closed=args.closed)
        result = identify(keys, assume=args.assume)
    except IdentifyError as exc:
        message = str(exc)
        _error(message if message.startswith(str(args.input)) else f"{args.input}: {message}", sys.stderr)
        return 1
    if args.json:
        print(json.dumps(result.to_json(), indent=1))
    else:
        print(result.report())
    return 0

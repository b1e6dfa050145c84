"""``tcbviz vectors``: the conformance vectors, their schema and harnesses, or a run of them."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from tcbviz.cli._common import STDOUT, _error, _output_file, _written


def add_vectors(commands: Any) -> None:
    vectors = commands.add_parser(
        "vectors",
        help="write the conformance vectors, or run an implementation against them",
        description="Write the conformance vectors (JSON: inputs and exact expected outputs of "
        "every case), their JSON Schema, or an example harness in C or JavaScript; or run "
        "tcbviz, VTK's vtkKochanekSpline or the splines package against them and say which "
        "cases pass.",
    )
    vectors.add_argument(
        "--out",
        type=_output_file,
        metavar="PATH",
        help="where to write the vectors (or, with --harness or --schema, that file); - for stdout",
    )
    what = vectors.add_mutually_exclusive_group()
    what.add_argument("--schema", action="store_true", help="write the JSON Schema instead of the vectors")
    what.add_argument(
        "--harness",
        choices=("c", "js"),
        help="write the example harness: c (tcb_conformance.c, needs libcjson) or js (for tcb.js)",
    )
    what.add_argument(
        "--run",
        choices=("tcbviz", "vtk", "splines"),
        help="run this implementation against the vectors and print which cases fail (exit 1 when one does)",
    )
    what.add_argument(
        "--diagnose",
        metavar="RECORDING",
        help="say which known variant of TCB reproduces the outputs a C or JavaScript harness "
        "recorded (its --record FILE), in one sentence",
    )
    what.add_argument(
        "--regenerate",
        action="store_true",
        help="compute the vectors afresh in 200-bit arithmetic (needs mpmath) instead of "
        "copying the shipped file; the bytes are the same on every machine",
    )


def _vectors(args: argparse.Namespace) -> int:
    from importlib import resources

    from tcbviz.conformance import _vectors as vectors

    if args.diagnose is not None:
        return _diagnose(args)
    if args.run is not None:
        from tcbviz.conformance import _harness as harness
        from tcbviz.conformance import _peers as peers

        if args.out is not None:
            _error("--run prints its report; --out does not apply (redirect the output instead)", sys.stderr)
            return 2
        implementation = harness.tcbviz_implementation if args.run == "tcbviz" else peers.PEERS[args.run]
        report = harness.run(implementation)
        print(report.summary())
        return 1 if report.failed else 0
    here = resources.files("tcbviz.conformance")
    if args.schema:
        blob, default = here.joinpath("data/vectors.schema.json").read_bytes(), "vectors.schema.json"
    elif args.harness == "c":
        blob, default = here.joinpath("c/tcb_conformance.c").read_bytes(), "tcb_conformance.c"
    elif args.harness == "js":
        blob, default = here.joinpath("run_vectors.js").read_bytes(), "run_vectors.js"
    elif args.regenerate:
        blob, default = vectors.dumps(vectors.generate()), "vectors.json"
    else:
        blob, default = vectors.shipped_bytes(), "vectors.json"
    if args.out is None:
        _error(f"give --out PATH for {default} (or --out - to write it to stdout)", sys.stderr)
        return 2
    if not _written(args.out, blob):
        return 1
    if str(args.out) != STDOUT:
        print(f"tcbviz: wrote {args.out} ({len(blob):,} bytes)")
    return 0


def _diagnose(args: argparse.Namespace) -> int:
    from tcbviz._files import FileRefused
    from tcbviz.conformance import _recorded as recorded

    if args.out is not None:
        _error("--diagnose prints one sentence; --out does not apply", sys.stderr)
        return 2
    try:
        report = recorded.replay(recorded.load(args.diagnose))
    except (FileRefused, recorded.RecordingError) as exc:
        _error(str(exc), sys.stderr)
        return 2
    print(report.diagnosis())
    return 0

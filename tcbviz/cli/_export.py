"""``tcbviz export``: a curve for another tool, every target checked before any is written."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from tcbviz.cli._common import STDOUT, _error, _non_negative, _output_file, _UserError, _write_outputs
from tcbviz.cli._curve import _curve, add_curve_options
from tcbviz.export import FORMATS as EXPORT_FORMATS
from tcbviz.export import SUFFIXES as _EXPORT_SUFFIXES


def add_export(commands: Any) -> None:
    export = commands.add_parser(
        "export",
        help="write a curve for another tool: glTF, SVG, key tables, Blender",
        description="Write the curve of a key file exactly, one key per TCB key, for the tools "
        "that read it: glTF 2.0 (.gltf, .glb: a CUBICSPLINE translation), SVG (one path of cubic "
        "Béziers), key tables (time, value, in/out velocity per key, as glTF, Unity and Unreal "
        "keep them; or Bézier handles, as Blender keeps them), or a Blender script "
        "that builds the F-curves. A key table or glTF file is read back as its own curve.",
    )
    export.add_argument("keys", type=Path, metavar="KEYS", help="a key file, a key table or a glTF file")
    export.add_argument(
        "--out",
        type=_output_file,
        required=True,
        metavar="PATH",
        help="the file to write; - for standard output",
    )
    export.add_argument(
        "--to",
        choices=EXPORT_FORMATS,
        help="the format (default: from the suffix of --out: .gltf, .glb, .svg, .py)",
    )
    add_curve_options(export)
    export.add_argument(
        "--y",
        choices=("up", "down"),
        default=None,
        help="SVG only: up (default, as tcbviz's figures: the file holds -y) or down (y as it is)",
    )
    export.add_argument(
        "--linear-samples",
        type=_non_negative,
        default=None,
        metavar="N",
        help="glTF only: also a LINEAR animation with N samples per segment, for readers without CUBICSPLINE",
    )
    export.add_argument(
        "--bin",
        action="store_true",
        help=".gltf only: write the buffer beside the file (PATH with .bin) instead of embedding it",
    )


def _export(args: argparse.Namespace) -> int:
    from tcbviz.export import ExportError, export
    from tcbviz.export._gltf import time_offset, to_gltf_and_bin

    to = args.to or _EXPORT_SUFFIXES.get(args.out.suffix.lower())
    if to is None:
        _error(
            f"--out {args.out}: say which format with --to ({', '.join(EXPORT_FORMATS)}); only "
            f"{', '.join(_EXPORT_SUFFIXES)} tell it by their suffix",
            sys.stderr,
        )
        return 2
    refused = _export_options_refused(args, to)
    if refused:
        _error(refused, sys.stderr)
        return 2
    try:
        spline = _curve(args)
        options: dict[str, Any] = {}
        if to == "svg":
            options["y"] = args.y or "up"
        if to in ("gltf", "glb"):
            options["linear_samples"] = args.linear_samples or 0
        if args.bin:
            bin_path = args.out.with_suffix(".bin")
            text, blob = to_gltf_and_bin(spline, bin_path.name, **options)
            files = [(bin_path, blob), (args.out, text)]
        else:
            files = [(args.out, export(spline, to, **options))]
    except _UserError as exc:
        _error(str(exc), sys.stderr)
        return 1
    except ExportError as exc:
        _error(f"{args.keys}: {exc}", sys.stderr)
        return 1
    if not _write_outputs(files):
        return 1
    if str(args.out) != STDOUT:
        names = " and ".join(str(path) for path, _ in files)
        print(f"tcbviz: {len(spline.points)} keys exported as {to} into {names}")
    if to == "blender-py":
        from tcbviz.export._blender import limits

        for warning in limits(spline):
            print(f"tcbviz: warning: {warning}", file=sys.stderr)
    if to in ("gltf", "glb") and time_offset(spline):
        shift = -time_offset(spline)
        print(
            f"tcbviz: the times are shifted by +{shift!r} to start at 0 (glTF times cannot be "
            f"negative); extras.tcbviz.time_offset records {-shift!r}",
            file=sys.stderr,
        )
    return 0


def _export_options_refused(args: argparse.Namespace, to: str) -> str | None:
    """Why the options do not fit the format ``to`` (an option another format takes is
    refused, never ignored), or None."""
    if args.y is not None and to != "svg":
        return f"--y applies to SVG only; the format here is {to}"
    if args.linear_samples is not None and to not in ("gltf", "glb"):
        return f"--linear-samples applies to glTF (.gltf, .glb) only; the format here is {to}"
    if args.bin and to != "gltf":
        return "--bin applies to .gltf only (a .glb holds its buffer)"
    if args.bin and str(args.out) == STDOUT:
        return f"--bin writes two files; --out {STDOUT} is one stream (embed the buffer: leave out --bin)"
    if args.bin and args.out.suffix.lower() == ".bin":
        return f"--bin writes the buffer to {args.out}, the same file as --out; give --out a .gltf name"
    named = _EXPORT_SUFFIXES.get(args.out.suffix.lower())
    if named is not None and named != to:
        return f"--out {args.out} names a {named} file, but --to is {to}; make them agree"
    return None

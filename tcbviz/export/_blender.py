r"""A TCB curve into Blender, exactly: a script that builds the F-curves from the Bézier keys.

Blender's own glTF importer cannot carry a TCB curve. It reads a ``CUBICSPLINE`` sampler's
values and drops its tangents (``io_scene_gltf2/blender/imp/animation_node.py``, Blender
5.2: ``values[1::3]`` under ``# TODO manage tangent?``), and then lets Blender invent AUTO
handles, so the imported motion is another curve (tests/export/test_export_readers.py measures
it). An F-curve is a cubic Bézier in (frame, value) per channel, however, and a TCB
segment is one exactly: handles at :math:`t_k \pm \Delta/3` in time and
:math:`P_k \pm \Delta T/3` in value (:func:`tcbviz.export.bezier_keys`), of type
FREE so that Blender keeps them. With the handles at a third of the interval in time,
Blender's solve for the Bézier parameter at a frame is exact, and ``fcurve.evaluate`` gives
the curve to Blender's float32.

:func:`to_script` writes a self-contained Python script with the keys in it; run it in
Blender (``blender --python curve.py``, or the Text editor's Run Script) and it animates the
location of an Empty named after the curve, one key per TCB key, at the scene's frame rate.
"""

from __future__ import annotations

from tcbviz import __version__
from tcbviz.core._hermite_spline import HermiteSpline
from tcbviz.export import ExportError
from tcbviz.export._numbers import shortest
from tcbviz.export._tables import bezier_keys

#: Blender's last and first animation frames (``MAXFRAME``, ``MINAFRAME`` in DNA_scene_types.h):
#: a key beyond them is clamped, so the script refuses such a motion.
MAX_FRAME = 1048574
#: The frame rate the export's warnings assume (Blender's default scene; build() takes the
#: scene's own).
DEFAULT_FPS = 24.0
#: Blender evaluates an F-curve segment as constant when its two keys and two handles differ by
#: less than FLT_EPSILON, absolutely (fcurve_eval_keyframes_interpolate in
#: source/blender/blenkernel/intern/fcurve.cc): a curve of size 1e-7 becomes steps.
FLT_EPSILON = float(2.0**-23)

#: The code of the script after its data: ``build(obj=None, fps=None)``.
BUILD = '''

MAX_FRAME = 1048574  # Blender's last frame (and minus it, its first animation frame)


def build(obj=None, fps=None, name="TCB curve"):
    """Animate obj.location (a new Empty by default) with the keys above; return the object.

    Times are seconds; frame = time * fps, fps the scene's frame rate unless given.
    Handles are FREE, at a third of each interval in time: Blender evaluates the TCB curve
    exactly, to its float32. A motion past Blender's frame range is refused (Blender would
    clamp its keys); the scene's range is set to the motion's, from frame 0 at the earliest.
    """
    import math

    import bpy

    scene = bpy.context.scene
    if fps is None:
        fps = scene.render.fps / scene.render.fps_base
    first, last = TIMES[0] * fps, TIMES[-1] * fps
    if max(abs(first), abs(last)) > MAX_FRAME:
        raise ValueError(
            f"at {fps:g} fps the motion's keys reach frames {first:.1f} to {last:.1f}, past "
            f"Blender's range of -{MAX_FRAME} to {MAX_FRAME}: give build() a lower fps or rescale the times"
        )
    if obj is None:
        obj = bpy.data.objects.new(name, None)
        scene.collection.objects.link(obj)
    obj.animation_data_create()
    if obj.animation_data.action is None:
        obj.animation_data.action = bpy.data.actions.new(name)
    action = obj.animation_data.action
    free = bpy.types.Keyframe.bl_rna.properties["handle_left_type"].enum_items["FREE"].value
    bezier = bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items["BEZIER"].value
    count = len(TIMES)
    for axis in range(DIMENSION):
        fcurve = action.fcurve_ensure_for_datablock(obj, "location", index=axis)
        fcurve.keyframe_points.clear()
        fcurve.keyframe_points.add(count)
        points = fcurve.keyframe_points  # foreach_set: one call per property, not per key
        points.foreach_set("interpolation", [bezier] * count)
        points.foreach_set("handle_left_type", [free] * count)
        points.foreach_set("handle_right_type", [free] * count)
        for prop, times, values in (
            ("co", TIMES, VALUES), ("handle_left", LEFT_TIMES, LEFT), ("handle_right", RIGHT_TIMES, RIGHT)
        ):
            points.foreach_set(prop, [x for t, v in zip(times, values) for x in (t * fps, v[axis])])
        fcurve.update()
    start = math.floor(TIMES[0] * fps)
    if start < 0:
        print(f"tcbviz: the motion starts at frame {TIMES[0] * fps:.1f}; a scene starts at frame 0 at the "
              "earliest, so the frames before it are in the F-curves but outside the scene's range")
    scene.frame_start = max(0, start)
    scene.frame_end = max(scene.frame_start, math.ceil(TIMES[-1] * fps))
    return obj


if __name__ == "__main__":
    build()
'''


def limits(spline: HermiteSpline, fps: float = DEFAULT_FPS) -> list[str]:
    """What Blender will not show as this curve, at ``fps`` frames per second: one sentence
    each (none when Blender plays it exactly to its float32).

    - A segment whose keys and handles in one channel differ by less than
      :data:`FLT_EPSILON` (absolutely, in float32) is evaluated as constant.
    - A motion past frame :data:`MAX_FRAME` is refused by the script (Blender would clamp).
    - A motion that starts before 0 s starts before any scene's first frame.
    """
    import numpy as np

    keys = bezier_keys(spline)
    found = []
    value, left, right = (np.asarray(keys[k], dtype=np.float32) for k in ("value", "left", "right"))
    v1, v2, v3, v4 = value[:-1], right[:-1], left[1:], value[1:]
    with np.errstate(over="ignore", invalid="ignore"):
        flat = (
            (np.abs(v1 - v4) < FLT_EPSILON)
            & (np.abs(v2 - v3) < FLT_EPSILON)
            & (np.abs(v3 - v4) < FLT_EPSILON)
        )
        moving = np.ptp(np.stack([v1, v2, v3, v4]), axis=0) > 0
    steps = int((flat & moving).sum())
    if steps:
        found.append(
            f"Blender evaluates {steps} segment channel{'s' * (steps != 1)} of this curve as constant: "
            f"their keys and handles differ by less than FLT_EPSILON ({FLT_EPSILON:.3g}), which Blender "
            "treats as flat; scale the points up (Blender units are metres: a curve of 1e-7 is steps)"
        )
    first, last = float(keys["t"][0]) * fps, float(keys["t"][-1]) * fps
    if max(abs(first), abs(last)) > MAX_FRAME:
        found.append(
            f"at {fps:g} fps the motion reaches frame {max(abs(first), abs(last)):.0f}, past Blender's last "
            f"frame {MAX_FRAME}: the script refuses it; build(fps=...) with a lower rate, "
            "or rescale the times"
        )
    if spline.times[0] < 0:
        found.append(
            f"the motion starts at {float(spline.times[0])!r} s, before frame 0, where every Blender scene "
            "starts at the earliest: those frames are in the F-curves but outside the scene's range"
        )
    return found


def _list(values: object) -> str:
    if isinstance(values, list):
        return "[" + ", ".join(_list(v) for v in values) + "]"
    return shortest(values)  # type: ignore[arg-type]


def to_script(spline: HermiteSpline) -> bytes:
    """The Blender script of a 1- to 3-D curve (channels beyond the curve's stay untouched).

    Raises
    ------
    ExportError
        If the curve has more than 3 coordinates (a location has 3).
    """
    if spline.dim > 3:
        raise ExportError(f"Blender animates a location of 3 coordinates; these keys have {spline.dim}")
    keys = bezier_keys(spline)
    rule = f"rule {spline.rule}, " if spline.rule else ""
    lines = [
        f'"""A TCB curve for Blender, written by tcbviz {__version__}: {rule}ends {spline.ends},',
        f"{len(spline.points)} keys ({len(keys['t'])} rows). Run it in Blender; see build() below.",
        '"""',
        "",
        f"DIMENSION = {spline.dim}",
        f"TIMES = {_list(keys['t'].tolist())}",
        f"VALUES = {_list(keys['value'].tolist())}",
        f"LEFT_TIMES = {_list(keys['left_t'].tolist())}",
        f"LEFT = {_list(keys['left'].tolist())}",
        f"RIGHT_TIMES = {_list(keys['right_t'].tolist())}",
        f"RIGHT = {_list(keys['right'].tolist())}",
    ]
    return ("\n".join(lines) + BUILD).encode()

r"""A TCB curve into Blender, exactly: a script that builds the F-curves from the Bézier keys.

Blender's own glTF importer cannot carry a TCB curve. It reads a ``CUBICSPLINE`` sampler's
values and drops its tangents (``io_scene_gltf2/blender/imp/animation_node.py``, Blender
5.2: ``values[1::3]`` under ``# TODO manage tangent?``), and then lets Blender invent AUTO
handles, so the imported motion is another curve (tests/test_export_readers.py measures
it). An F-curve is a cubic Bézier in (frame, value) per channel, however, and a TCB
segment is one exactly: handles at :math:`t_k \pm \Delta/3` in time and
:math:`P_k \pm \Delta T/3` in value (:func:`tcbviz.export.tables.bezier_keys`), of type
FREE so that Blender keeps them. With the handles at a third of the interval in time,
Blender's solve for the Bézier parameter at a frame is exact, and ``fcurve.evaluate`` gives
the curve to Blender's float32.

:func:`to_script` writes a self-contained Python script with the keys in it; run it in
Blender (``blender --python curve.py``, or the Text editor's Run Script) and it animates the
location of an Empty named after the curve, one key per TCB key, at the scene's frame rate.
"""

from __future__ import annotations

from tcbviz import __version__
from tcbviz.core.hermite_spline import HermiteSpline
from tcbviz.export import ExportError
from tcbviz.export._numbers import shortest
from tcbviz.export.tables import bezier_keys

#: The code of the script after its data: ``build(obj=None, fps=None)``.
BUILD = '''

def build(obj=None, fps=None, name="TCB curve"):
    """Animate obj.location (a new Empty by default) with the keys above; return the object.

    Times are seconds; frame = time * fps, fps the scene's frame rate unless given.
    Handles are FREE, at a third of each interval in time: Blender evaluates the TCB curve
    exactly, to its float32.
    """
    import bpy

    scene = bpy.context.scene
    if fps is None:
        fps = scene.render.fps / scene.render.fps_base
    if obj is None:
        obj = bpy.data.objects.new(name, None)
        scene.collection.objects.link(obj)
    obj.animation_data_create()
    if obj.animation_data.action is None:
        obj.animation_data.action = bpy.data.actions.new(name)
    action = obj.animation_data.action
    for axis in range(DIMENSION):
        fcurve = action.fcurve_ensure_for_datablock(obj, "location", index=axis)
        fcurve.keyframe_points.clear()
        fcurve.keyframe_points.add(len(TIMES))
        for k, point in enumerate(fcurve.keyframe_points):
            point.interpolation = "BEZIER"
            point.handle_left_type = point.handle_right_type = "FREE"
            point.co = (TIMES[k] * fps, VALUES[k][axis])
            point.handle_left = (LEFT_TIMES[k] * fps, LEFT[k][axis])
            point.handle_right = (RIGHT_TIMES[k] * fps, RIGHT[k][axis])
        fcurve.update()
    scene.frame_start = int(TIMES[0] * fps)
    scene.frame_end = int(-(-TIMES[-1] * fps // 1))
    return obj


if __name__ == "__main__":
    build()
'''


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

"""The regression engine, for anyone's figures: three layers, stack-aware verdicts, baselines.

The public surface:

- :func:`~tcbviz.regression.compare.check_figure`: a rendered figure against its baseline
  under a folder;
- :func:`~tcbviz.regression.rendered`: anyone's matplotlib Figure, pyvista Plotter or mesh,
  as the engine's rendered figure (its PNG, data layer and text-free layer), with no style
  forced on it;
- :class:`~tcbviz.regression.Rendered` and :class:`~tcbviz.regression.Subject`: what the
  engine compares, for a client that renders its figures itself (tcbviz's own figures are
  one such client: the engine knows nothing of splines or of their registry);
- :func:`~tcbviz.regression.check_figures_equal`: two figures against each other, no baseline;
- :class:`~tcbviz.regression.baseline.Baselines`: the baseline folder, the one API to it
  (``Baselines(root).write(rendered)`` approves a rendered figure: its files and manifest
  entry);
- :class:`~tcbviz.regression.compare.Tolerance`, :class:`~tcbviz.regression.compare.FigureCheck`,
  :class:`~tcbviz.regression.compare.FigureMismatch`,
  :func:`~tcbviz.regression.images.compare_images`, :func:`~tcbviz.regression.compare.compare_data`.

In pytest the ``figure_regression`` fixture and the ``tcbviz_figure`` marker do all of this
(:mod:`tcbviz.regression.pytest_plugin`); see the docs' "Image regression tests" and "Coming from
pytest-mpl or pytest-pyvista".
"""

from typing import Any

#: Each public name and the module it lives in, imported when first used (PEP 562): the
#: pytest plugin, which every pytest run of a project that installs tcbviz loads, imports this
#: package, and must not pay for numpy, matplotlib or the figure registry until a figure is
#: checked.
_LAZY = {
    "DEFAULT_TOLERANCE": "tcbviz.regression.compare",
    "FigureCheck": "tcbviz.regression.compare",
    "FigureMismatch": "tcbviz.regression.compare",
    "ImageDiff": "tcbviz.regression.images",
    "Tolerance": "tcbviz.regression.compare",
    "check_figure": "tcbviz.regression.compare",
    "compare_images": "tcbviz.regression.images",
    "compare_data": "tcbviz.regression.datadiff",
    "EqualityCheck": "tcbviz.regression.equal",
    "check_figures_equal": "tcbviz.regression.equal",
    "FigureNameError": "tcbviz.regression.user",
    "rendered": "tcbviz.regression.user",
    "Baselines": "tcbviz.regression.baseline",
    "Rendered": "tcbviz.regression.rendered",
    "Subject": "tcbviz.regression.rendered",
}
_RENAMED: dict[str, str] = {}

__all__ = sorted(_LAZY)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), _RENAMED.get(name, name))
        globals()[name] = value  # once imported, an ordinary attribute
        return value
    raise AttributeError(f"module 'tcbviz.regression' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])

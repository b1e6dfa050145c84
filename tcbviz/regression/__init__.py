"""The regression engine, for anyone's figures: three layers, stack-aware verdicts, baselines.

The public surface:

- :func:`~tcbviz.regression.check_figure`: a rendered figure against its baseline
  under a folder;
- :func:`~tcbviz.regression.rendered`: anyone's matplotlib Figure, pyvista Plotter or mesh,
  as the engine's rendered figure (its PNG, data layer and text-free layer), with no style
  forced on it;
- :class:`~tcbviz.regression.Rendered` and :class:`~tcbviz.regression.Subject`: what the
  engine compares, for a client that renders its figures itself (tcbviz's own figures are
  one such client: the engine knows nothing of splines or of their registry);
- :func:`~tcbviz.regression.check_figures_equal`: two figures against each other, no baseline;
- :class:`~tcbviz.regression.Baselines`: the baseline folder, the one API to it
  (``Baselines(root).write(rendered)`` approves a rendered figure: its files and manifest
  entry);
- :class:`~tcbviz.regression.Tolerance`, :class:`~tcbviz.regression.FigureCheck`,
  :class:`~tcbviz.regression.FigureMismatch`,
  :func:`~tcbviz.regression.compare_images`, :func:`~tcbviz.regression.compare_data`.

In pytest the ``figure_regression`` fixture and the ``tcbviz_figure`` marker do all of this
(:class:`tcbviz.regression.FigureRegression`); see the docs' "Image regression tests" and "Coming from
pytest-mpl or pytest-pyvista".
"""

from tcbviz._lazy import attach

#: Each public name and the private module it lives in, imported when first used: the
#: pytest plugin, which every pytest run of a project that installs tcbviz loads, imports this
#: package, and must not pay for numpy or matplotlib until a figure is checked.
_HOMES = {
    "DEFAULT_TOLERANCE": "._compare",
    "FigureCheck": "._compare",
    "FigureMismatch": "._compare",
    "Tolerance": "._compare",
    "check_figure": "._compare",
    "judge": "._compare",
    "ImageDiff": "._images",
    "compare_images": "._images",
    "compare_data": "._datadiff",
    "EqualityCheck": "._equal",
    "check_figures_equal": "._equal",
    "FigureNameError": "._user",
    "check_name": "._user",
    "rendered": "._user",
    "Baselines": "._baseline",
    "BaselineError": "._baseline",
    "Rendered": "._rendered",
    "Subject": "._rendered",
    "FigureRegression": "._plugin",
}
__all__ = sorted(_HOMES)
__getattr__, __dir__ = attach(__name__, _HOMES)

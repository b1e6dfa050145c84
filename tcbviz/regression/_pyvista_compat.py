"""pytest-pyvista's ``verify_image_cache`` fixture run by tcbviz's engine (``pytest --tcbviz-mpl``).

A project with a pytest-pyvista suite switches with the same one flag as a pytest-mpl suite:
its tests keep asking for ``verify_image_cache`` and calling ``Plotter.show()`` (or a mesh's
``plot()``), and every plotter shown is checked through tcbviz's three layers just before it
closes, in the folder pytest-pyvista would use (``--image_cache_dir``, else the ini value
``image_cache_dir``, relative to pytest's root; ``image_cache_dir/`` by default), under the
name pytest-pyvista would give its PNG: the test's name without ``test_``, then ``_1``,
``_2`` for its second and third plotter. Modelled on pytest-pyvista 0.3's
``pytest_pyvista.py`` (its ``VerifyImageCache``, the ``verify_image_cache`` fixture and
``_get_option_from_config_or_ini``), in tcbviz's own words.

What the fixture's attributes do here: ``skip`` (and ``windows_skip_image_cache`` and
``macos_skip_image_cache`` on those systems) leaves the plotter unchecked, as in
pytest-pyvista; ``high_variance_test`` and the four thresholds (``error_value`` ...) have
no counterpart (they widen an image RMS; the layers have their own tolerances and report
drift across stacks instead of failing it) and are taken and not used;
``allow_useless_fixture`` lets a test ask for the fixture and show nothing.

pytest-pyvista's options, where they have a meaning (:func:`configure`): ``--reset_image_cache``
is ``--tcbviz-accept``; ``--add_missing_images`` accepts the figures that have no baseline
yet and compares the rest; ``--ignore_image_cache`` checks no plotter (the run's other figures
still are); ``--allow_useless_fixture`` as above. The others (``--generated_image_dir``,
``--failed_image_dir``, ``--reset_only_failed``, ``--image_format`` ...) are taken and not
used: the results folder (``--tcbviz-results``) holds each failure's three layers and diffs.
Where pytest-pyvista is not installed tcbviz defines these options and its ini names itself
(:func:`add_options`), so that a project that removed it keeps its flags and configuration.
"""

from __future__ import annotations

import os
import platform
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tcbviz.regression._mpl_compat import peer_option

#: pytest-pyvista's command-line options (0.3) and how they store: those tcbviz reads first.
OPTIONS = {
    "image_cache_dir": "store", "reset_image_cache": "store_true", "add_missing_images": "store_true",
    "ignore_image_cache": "store_true", "allow_useless_fixture": "store_true",
    "generated_image_dir": "store", "failed_image_dir": "store", "reset_only_failed": "store_true",
    "allow_unused_generated": "store_true", "disallow_unused_cache": "store_true",
    "generate_subdirs": "store_true", "image_format": "store", "max_image_size": "store",
}  # fmt: skip
#: Its ini names (none has a default: pytest-pyvista sets them when it reads them).
INI = ("image_cache_dir", "generated_image_dir", "failed_image_dir", "generate_subdirs", "image_format",
       "max_image_size")  # fmt: skip
_ACCEPT_MISSING = pytest.StashKey[bool]()
_CALL_PASSED = pytest.StashKey[bool]()


def add_options(parser: pytest.Parser) -> None:
    """pytest-pyvista's options and ini names, for a run without pytest-pyvista installed."""
    group = parser.getgroup("tcbviz", "figure regression tests (tcbviz)")
    for name, action in OPTIONS.items():
        group.addoption(
            f"--{name}", action=action, default=None, help=f"pytest-pyvista's {name}, read under --tcbviz-mpl"
        )
    for name in INI:
        parser.addini(name, f"pytest-pyvista's {name} (--tcbviz-mpl)", default=None)


def cache_folder(config: pytest.Config) -> Path:
    """Where pytest-pyvista keeps the images: ``--image_cache_dir``, else the ini value, else
    ``image_cache_dir``; relative to pytest's root directory, as pytest-pyvista has it."""
    given = peer_option(config, "image_cache_dir")
    if given is None:
        try:
            given = config.getini("image_cache_dir")
        except ValueError:
            given = None
    return Path(config.rootpath) / (given or "image_cache_dir")


def configure(config: pytest.Config, state: Any) -> None:
    """Read pytest-pyvista's options into the session (``state``) and put the fixture in reach.

    The fixture is registered here, after every installed plugin: where pytest-pyvista is
    installed too, tcbviz's ``verify_image_cache`` is the one its tests get under the flag
    (pytest uses the last definition of a name), and pytest-pyvista's otherwise.
    """
    if peer_option(config, "reset_image_cache"):
        state.accept = True
    config.stash[_ACCEPT_MISSING] = bool(peer_option(config, "add_missing_images"))
    import sys

    config.pluginmanager.register(sys.modules[__name__], "tcbviz-pyvista")


def image_name(test_name: str, calls: int) -> str:
    """pytest-pyvista's name for a test's plotter, without its extension: the test's name
    without ``test_``, and ``_N`` for its plotter after the first; a parameter set's
    ``[`` and ``]`` and any other character a baseline name cannot hold made ``_``."""
    name = test_name.removeprefix("test_") + (f"_{calls}" if calls else "")
    name = name.replace("[", "_").replace("]", "").replace("/", "_")
    return re.sub(r"[^A-Za-z0-9._-]", "_", name).lstrip("._-") or "figure"


class VerifyImageCache:
    """What ``verify_image_cache`` gives a test under ``--tcbviz-mpl``: called with each
    plotter just before it closes, it checks it against its baseline.

    The attributes a pytest-pyvista test sets are here (the module's docstring says which act).
    """

    def __init__(self, checker: Any, test_name: str, *, ignore: bool = False) -> None:
        self._checker = checker
        self.test_name = test_name
        self.ignore_image_cache = ignore
        self.skip = False
        self.windows_skip_image_cache = False
        self.macos_skip_image_cache = False
        self.high_variance_test = False
        self.error_value, self.warning_value = 500.0, 200.0  # pytest-pyvista's, not used
        self.var_error_value, self.var_warning_value = 1000.0, 1000.0
        self.allow_useless_fixture: bool | None = None
        self.n_calls = 0
        self._keep: list[Any] = []  # pyvista holds a close callback by weak reference

    @property
    def skipped(self) -> bool:
        return (
            self.skip
            or self.ignore_image_cache
            or (os.name == "nt" and self.windows_skip_image_cache)
            or (platform.system() == "Darwin" and self.macos_skip_image_cache)
        )

    def __call__(self, plotter: Any) -> None:
        __tracebackhide__ = True
        name = image_name(self.test_name, self.n_calls)
        self.n_calls += 1
        if self.skipped:
            return
        plotter._before_close_callback = None  # a failure raised here must not run it again
        self._checker.check(plotter, name)


@pytest.fixture
def verify_image_cache(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> Iterator[Any]:
    """pytest-pyvista's fixture, run by tcbviz: every plotter the test shows is checked just
    before it closes (see :mod:`tcbviz.regression._pyvista_compat`)."""
    import pyvista

    from tcbviz.regression._plugin import _SESSION, FigureRegression, _cache_of

    config = request.config
    checker = FigureRegression(
        config.stash[_SESSION], request.node, _cache_of(config), baselines=cache_folder(config)
    )
    checker.accept_missing = config.stash.get(_ACCEPT_MISSING, False)
    verify = VerifyImageCache(
        checker, request.node.name, ignore=bool(peer_option(config, "ignore_image_cache"))
    )
    show = pyvista.Plotter.show

    def checked_show(plotter: Any, *args: Any, **kwargs: Any) -> Any:
        theirs = kwargs.pop("before_close_callback", None)
        if theirs is None:  # what show() would run otherwise: the theme's
            theirs = getattr(pyvista.global_theme, "before_close_callback", None)

        def before_close(shown: Any) -> None:
            __tracebackhide__ = True
            if theirs is not None:
                theirs(shown)
            verify(shown)

        verify._keep.append(before_close)
        return show(plotter, *args, before_close_callback=before_close, **kwargs)

    monkeypatch.setattr(pyvista.Plotter, "show", checked_show)
    yield verify
    useless = verify.allow_useless_fixture
    if useless is None:
        useless = bool(peer_option(config, "allow_useless_fixture"))
    if (
        not useless
        and not verify.skipped
        and verify.n_calls == 0
        and request.node.stash.get(_CALL_PASSED, False)
    ):
        pytest.fail(
            f"{request.node.name} asks for verify_image_cache but showed no plotter: call show() "
            "or plot(), or set verify_image_cache.allow_useless_fixture = True"
        )


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo[None]) -> Any:
    """Note on the item whether its call passed: the fixture's teardown asks."""
    report = yield
    if report.when == "call":
        item.stash[_CALL_PASSED] = report.passed
    return report

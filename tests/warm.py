"""``python -m MODULE ARGS`` forked from one warm interpreter, instead of started afresh.

The suite starts a few hundred short Python processes: pytest runs of a project (pytester),
``python -m tcbviz`` and ``python -m sphinx``. Each new interpreter spent about a second
importing numpy, scipy, matplotlib, Pillow and pytest before doing its few tenths of a second
of work. Here one helper process imports those libraries once (and nothing of tcbviz, nor of
the tests), then forks a child for each run. A child is a fresh process in every way a run
can see: its own working folder, environment, ``sys.argv``, ``sys.path`` and standard
streams, and no module of tcbviz or of the project imported yet; its changes (a mutation, a
patched module, an rcParam) die with it.

What a fork cannot give is run as a real subprocess instead, so that no test depends on
where it runs: an environment that changes how the interpreter, matplotlib or pyvista
starts (``PYTHON*`` but ``PYTHONPATH``, ``MPL*``, ``PYVISTA*``), a working folder with its
own ``matplotlibrc``, or a library on ``PYTHONPATH`` that shadows one the helper has
imported.

The helper reads one JSON request per line on its standard input and answers with two
lines: the child's pid when it starts, and its exit status when it ends.
"""

from __future__ import annotations

import atexit
import contextlib
import gc
import json
import os
import select
import signal
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

#: What the helper imports before it forks: the libraries every run needs, nothing of tcbviz.
PRELOAD = (
    "numpy",
    "scipy.interpolate",
    "scipy.optimize",
    "matplotlib",
    "matplotlib.figure",
    "matplotlib.pyplot",
    "matplotlib.backends.backend_agg",
    "pyvista",
    "PIL.Image",
    "PIL.PngImagePlugin",
    "pytest",
    "_pytest.pytester",
    "sphinx.application",
    "docutils.parsers.rst",
)
#: Environment variables that act while the interpreter or a preloaded library starts.
_STARTUP = ("PYTHON", "MPL", "PYVISTA")  # pyvista reads PYVISTA_OFF_SCREEN & co. on import


def _serve() -> None:  # pragma: no cover - runs in the helper process
    """The helper's loop: import the libraries, then fork one child per request."""
    import importlib

    os.environ.setdefault("MPLBACKEND", "agg")
    for name in PRELOAD:
        importlib.import_module(name)
    # What is imported now lives as long as any child: the collector need not walk it again in
    # each of them (pytest collects twice as it ends a run, ~0.1 s each over these libraries).
    gc.collect()
    gc.freeze()
    sys.stdout.write("ready\n")
    sys.stdout.flush()
    for line in sys.stdin:
        request = json.loads(line)
        pid = os.fork()
        if pid == 0:
            _child(request)
        sys.stdout.write(f"{pid}\n")
        sys.stdout.flush()
        _, status = os.waitpid(pid, 0)
        sys.stdout.write(f"{os.waitstatus_to_exitcode(status)}\n")
        sys.stdout.flush()


def _child(request: dict[str, Any]) -> None:  # pragma: no cover - runs in a forked child
    """Become ``python -m MODULE ARGS`` in the request's folder and environment, then exit."""
    import runpy

    code = 1
    try:
        signal.signal(signal.SIGINT, signal.default_int_handler)
        opened: dict[str, int] = {}
        for fd, (path, flags) in enumerate(
            [
                (request["stdin"], os.O_RDONLY),
                (request["stdout"], os.O_WRONLY),
                (request["stderr"], os.O_WRONLY),
            ]
        ):
            # one file for both streams is one descriptor, as 2>&1 (two would overwrite each other)
            os.dup2(opened[path] if path in opened else os.open(path, flags), fd)
            opened.setdefault(path, fd)
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        extra = [p for p in request["env"].get("PYTHONPATH", "").split(os.pathsep) if p]
        # as `python -m` does: the working folder first, then PYTHONPATH, then the rest
        sys.path[:] = [request["cwd"], *extra, *sys.path[1:]]
        sys.argv = [request["module"], *request["args"]]
        try:
            runpy.run_module(request["module"], run_name="__main__", alter_sys=True)
            code = 0
        except SystemExit as done:
            code = done.code if isinstance(done.code, int) else (0 if done.code is None else 1)
            if not isinstance(done.code, (int, type(None))):
                print(done.code, file=sys.stderr)
        except BaseException:
            import traceback

            traceback.print_exc()
            code = 1
    finally:
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(Exception):
                stream.flush()
        os._exit(code)


def end_server(process: subprocess.Popen, timeout: float) -> None:
    """End a process that serves requests read from its input, line by line, until it ends:
    its input closed, it leaves its loop (killed after ``timeout`` seconds if it does not)."""
    assert process.stdin is not None and process.stdout is not None
    process.stdin.close()
    try:
        process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
    process.stdout.close()


class _Helper:
    """The warm helper process of this test process (started on first use)."""

    def __init__(self) -> None:
        env = {**os.environ, "PYTHONPATH": ""}
        self.process = subprocess.Popen(
            [sys.executable, __file__],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env=env,
            cwd=tempfile.gettempdir(),
        )
        self.startup = {k: v for k, v in os.environ.items() if k.startswith(_STARTUP) and k != "PYTHONPATH"}
        atexit.register(self.close)
        if self._line(timeout=120) != "ready":
            raise RuntimeError("the warm helper did not start")

    def close(self) -> None:
        """End the helper: its input closed, it leaves its loop (killed if it does not)."""
        end_server(self.process, timeout=30)

    def _line(self, timeout: float | None) -> str | None:
        """The helper's next line, or None when ``timeout`` passes first."""
        assert self.process.stdout is not None
        if timeout is not None:
            ready, _, _ = select.select([self.process.stdout], [], [], timeout)
            if not ready:
                return None
        return self.process.stdout.readline().decode().strip()

    def can_fork(self, cwd: Path, env: dict[str, str]) -> bool:
        """Whether a fork is the same run as a new interpreter would make (module docstring)."""
        startup = {k: v for k, v in env.items() if k.startswith(_STARTUP) and k != "PYTHONPATH"}
        if startup != self.startup or (cwd / "matplotlibrc").exists():
            return False
        preloaded = {name.split(".")[0] for name in PRELOAD} | {"PIL", "_pytest", "docutils"}
        for entry in filter(None, env.get("PYTHONPATH", "").split(os.pathsep)):
            if any((Path(entry) / name).exists() for name in preloaded):
                return False
        return True

    def start(self, request: dict[str, Any]) -> int:
        assert self.process.stdin is not None
        self.process.stdin.write((json.dumps(request) + "\n").encode())
        self.process.stdin.flush()
        return int(self._line(timeout=60) or "-1")


_HELPER: list[_Helper] = []


def _helper() -> _Helper:
    if not _HELPER or _HELPER[0].process.poll() is not None:
        _HELPER[:] = [_Helper()]
    return _HELPER[0]


class WarmRun:
    """A started run, with the part of :class:`subprocess.Popen` that pytester uses."""

    stdin = None

    def __init__(self, helper: _Helper, pid: int) -> None:
        self.helper, self.pid = helper, pid
        self.returncode: int | None = None

    def wait(self, timeout: float | None = None) -> int:
        if self.returncode is None:
            line = self.helper._line(timeout)
            if line is None:
                raise subprocess.TimeoutExpired(f"pid {self.pid}", timeout or 0)
            self.returncode = int(line)
        return self.returncode

    def poll(self) -> int | None:
        """The exit status if the run has ended (the helper has said so), else None."""
        with contextlib.suppress(subprocess.TimeoutExpired):
            self.wait(timeout=0)
        return self.returncode

    def send_signal(self, sig: int) -> None:
        if self.returncode is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid, sig)

    def kill(self) -> None:
        self.send_signal(signal.SIGKILL)


def start(
    module: str, args: list[str], *, cwd: Path, env: dict[str, str], stdout: Path, stderr: Path, stdin: Path
) -> WarmRun | None:
    """Fork ``python -m module args``, its streams going to and coming from the given files;
    None where only a new interpreter gives the same run (the caller starts one)."""
    helper = _helper()
    if not helper.can_fork(Path(cwd), env):
        return None
    request = {
        "module": module,
        "args": [str(a) for a in args],
        "cwd": str(cwd),
        "env": dict(env),
        "stdout": str(stdout),
        "stderr": str(stderr),
        "stdin": str(stdin),
    }
    return WarmRun(helper, helper.start(request))


def popen(module: str, *args: str, cwd: Path, output: Path) -> WarmRun | subprocess.Popen:
    """``python -m module args`` started in ``cwd`` with this process's environment, forked from
    the warm helper where that is the same run, its output (both streams) kept in ``output``;
    returns a handle with :class:`subprocess.Popen`'s ``poll``, ``wait``, ``send_signal``."""
    env = dict(os.environ)
    stdin = output.with_name(output.name + ".stdin")
    for path in (stdin, output):
        path.write_bytes(b"")
    started = start(module, list(args), cwd=cwd, env=env, stdout=output, stderr=output, stdin=stdin)
    if started is not None:
        return started
    with output.open("wb") as sink:  # the child holds its own copy of the descriptor
        command = [sys.executable, "-m", module, *args]
        return subprocess.Popen(command, cwd=cwd, env=env, stdout=sink, stderr=sink)


def run(
    module: str,
    *args: str,
    cwd: Path | None = None,
    env: dict[str, str] | None = None,
    timeout: float | None = None,
    input: bytes | None = None,
    text: bool = False,
    check: bool = False,
) -> subprocess.CompletedProcess:
    """:func:`subprocess.run` of ``[sys.executable, "-m", module, *args]``, output captured
    (the same keywords and defaults), forked from the warm helper where that is the same run."""
    cwd = Path(cwd or os.getcwd())
    env = dict(os.environ if env is None else env)
    command = [sys.executable, "-m", module, *map(str, args)]
    with tempfile.TemporaryDirectory(prefix="warm-") as folder:
        streams = {name: Path(folder) / name for name in ("stdin", "stdout", "stderr")}
        for path in streams.values():
            path.write_bytes(b"")
        if input is not None:
            streams["stdin"].write_bytes(input)
        started = start(module, list(args), cwd=cwd, env=env, **streams)
        if started is None:
            return subprocess.run(
                command,
                cwd=cwd,
                env=env,
                timeout=timeout,
                input=input,
                capture_output=True,
                text=text,
                check=check,
            )
        try:
            code = started.wait(timeout)
        except subprocess.TimeoutExpired:
            started.kill()
            started.wait()
            raise subprocess.TimeoutExpired(command, timeout or 0) from None
        out, err = streams["stdout"].read_bytes(), streams["stderr"].read_bytes()
    done = subprocess.CompletedProcess(command, code, *((out.decode(), err.decode()) if text else (out, err)))
    if check:
        done.check_returncode()
    return done


if __name__ == "__main__":  # pragma: no cover
    _serve()

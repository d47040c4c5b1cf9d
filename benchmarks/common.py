"""Shared by the benchmark scripts: machine description, peak-memory probes,
fresh worker processes, and writing a table between the markers of
docs/performance.md."""

from __future__ import annotations

import json
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: The page the benchmark tables are written into.
PERFORMANCE = ROOT / "docs" / "performance.md"

__all__ = [
    "ROOT",
    "PERFORMANCE",
    "machine",
    "machine_line",
    "command_line",
    "PeakMemory",
    "run_worker",
    "write_doc_block",
    "publish",
    "median",
]


def median(values):
    """Median of a non-empty sequence."""
    v = sorted(values)
    mid = len(v) // 2
    return v[mid] if len(v) % 2 else 0.5 * (v[mid - 1] + v[mid])


def _cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def machine():
    """Dict describing the machine and the library versions."""
    import numpy
    import scipy

    try:
        from importlib.metadata import version

        cholespy = version("cholespy")
    except Exception:  # pragma: no cover - cholespy is a dependency
        cholespy = "not installed"
    mem = None
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                mem = int(line.split()[1]) * 1024
    except OSError:
        pass
    return {
        "nproc": os.cpu_count(),
        "cpu": _cpu_model(),
        "memory_bytes": mem,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "cholespy": cholespy,
        "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE", ""),
        "date": time.strftime("%Y-%m-%d"),
    }


def machine_line(info):
    """One Markdown line naming the machine."""
    mem = f", {info['memory_bytes'] / 2**30:.0f} GiB RAM" if info.get("memory_bytes") else ""
    blas = f", OPENBLAS_CORETYPE={info['OPENBLAS_CORETYPE']}" if info.get("OPENBLAS_CORETYPE") else ""
    return (
        f"Machine: {info['nproc']} cores ({info['cpu']}){mem}; Python {info['python']}, "
        f"numpy {info['numpy']}, scipy {info['scipy']}, cholespy {info['cholespy']}{blas}; {info['date']}."
    )


def command_line(script):
    """The command that is running, as typed from the repository root."""
    rel = os.path.relpath(Path(script).resolve(), ROOT)
    python = os.path.relpath(sys.executable, ROOT) if str(sys.executable).startswith(str(ROOT)) else "python"
    return " ".join([python, rel, *sys.argv[1:]])


def _status(field):
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


class PeakMemory:
    """Peak resident memory of this process above a starting point.

    ``start()`` resets the kernel's high-water mark (``/proc/self/clear_refs``,
    Linux) and remembers the current resident size; ``peak()`` is then
    ``VmHWM - VmRSS(start)`` in bytes: everything the process touched since,
    including what C libraries allocate (numpy's tracemalloc would miss
    those). Where the reset is not possible, the peak since process start
    (``ru_maxrss``) minus the start is used, which is still exact for a fresh
    process whose largest allocations come after ``start()``.
    """

    def start(self):
        self.reset = False
        try:
            with open("/proc/self/clear_refs", "w") as fh:
                fh.write("5")
            self.reset = True
        except OSError:
            pass
        self.base = _status("VmRSS") or 0

    def peak(self):
        hwm = _status("VmHWM")
        if hwm is None:
            import resource

            hwm = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
        return max(hwm - self.base, 0)


def run_worker(script, args, timeout=None):
    """Run ``script --worker ...`` in a fresh interpreter; return its JSON reply."""
    cmd = [sys.executable, str(script), *args]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    if proc.returncode != 0:
        raise RuntimeError(f"worker failed ({' '.join(args)}):\n{proc.stderr[-4000:]}")
    lines = [line for line in proc.stdout.splitlines() if line.startswith("{")]
    return json.loads(lines[-1])


def write_doc_block(name, text, page=PERFORMANCE):
    """Put ``text`` between ``<!-- bench:NAME:start -->`` and ``<!-- bench:NAME:end -->`` in ``page``.

    A page without them gets the pair appended at the end, under a
    "## Other benchmarks" heading (added if missing).
    """
    start, end = f"<!-- bench:{name}:start -->", f"<!-- bench:{name}:end -->"
    content = page.read_text() if page.exists() else "# Performance\n"
    if start not in content or end not in content:
        content = content.rstrip("\n") + "\n\n"
        if "## Other benchmarks" not in content:
            content += "## Other benchmarks\n\n"
        content += f"{start}\n{end}\n"
    pattern = re.compile(re.escape(start) + r".*?" + re.escape(end), re.S)
    content = pattern.sub(lambda _: f"{start}\n{text.strip()}\n{end}", content, count=1)
    page.write_text(content)


def publish(name, text, command, info, results, json_path=None, no_docs=False):
    """Write a benchmark's results: JSON (``json_path``, else ``results/NAME.json``) and its block in docs/performance.md.

    With ``no_docs`` (and no ``json_path``) nothing is written: quick runs only print.
    """
    path = json_path or (None if no_docs else str(Path(__file__).resolve().parent / "results" / f"{name}.json"))
    if path:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(json.dumps({"command": command, "machine": info, "results": results}, indent=1))
    if not no_docs:
        write_doc_block(name, text)

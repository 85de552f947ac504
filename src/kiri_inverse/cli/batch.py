"""``kiri-inverse batch``: one design per target, in parallel, with a summary.

Each target is designed by the design command itself (its options, after the batch's
own, apply to every target) in a process of its own (``python -m kiri_inverse.cli``), into ``FOLDER/NAME.dxf`` and
``FOLDER/NAME.json`` (and with ``--html`` ``FOLDER/NAME.html``); a target's failure is recorded with its exit code and message and
does not stop the others. ``FOLDER/summary.csv`` has a row a target and
``FOLDER/index.html`` a table of them with links to their files.

With ``--scheduler`` each design runs on a Dask cluster (:mod:`kiri_inverse.cluster`):
the target's bytes go to a worker, which designs it in a temporary folder of its own
and sends the files back, written here into ``FOLDER`` as a set (no shared file system
needed).
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from html import escape
from pathlib import Path

from ..errors import OptionError, OutputError
from .options import EXIT_CODES, PROG, TERMS, Parser, add_common, add_jobs, say_done
from .progress import PREFIX

__all__ = ["SOME_FAILED", "build_parser", "run"]

#: The batch's exit code when one target or more failed (each one's own is in the summary).
SOME_FAILED = 8
#: The summary's columns: the target, how its design ended, and its figures.
COLUMNS = ("target", "exit_code", "message", "eta_x", "eta_y", "eps_re", "n_ribbons", "to_predicted_rms_percent",
           "to_predicted_max_percent", "warnings", "dxf", "report", "html")


class _BatchParser(Parser):
    """Keeps the options it does not know: they are the design command's, for every target."""

    def parse_args(self, args=None, namespace=None):  # noqa: ANN001, ANN201 - argparse's signature
        known, rest = self.parse_known_args(args, namespace)
        known.design_options = rest
        return known


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``kiri-inverse batch``."""
    parser = _BatchParser(
        prog=f"{PROG} batch",
        description="Design a sheet for each target, in parallel: FOLDER/NAME.dxf and NAME.json for each, "
        "FOLDER/summary.csv and FOLDER/index.html for all. Options after these are the design command's "
        f"(see {PROG} --help) and apply to every target. Exit 0 when every target was designed, "
        f"{SOME_FAILED} when one or more failed (each one's own exit code and message are in the summary).",
    )
    parser.add_argument("targets", nargs="+", metavar="TARGET")
    parser.add_argument("-o", "--output", required=True, metavar="FOLDER", help="the folder for the outputs (made if missing)")
    parser.add_argument("--html", action="store_true", help="also write each target's HTML report, FOLDER/NAME.html")
    add_jobs(parser)
    add_common(parser)
    parser.set_defaults(run=run)
    return parser


def _design_one(argv: list[str], folder: str | None = None) -> tuple[int, str]:
    """Run the design command in a process of its own (a target that crashes it or takes
    all its memory takes nothing else down), in ``folder``; its exit code and its last
    line on stderr."""
    done = subprocess.run([sys.executable, "-m", "kiri_inverse.cli", *argv], capture_output=True, text=True,
                          check=False, cwd=folder)
    lines = [line for line in done.stderr.splitlines() if line.strip() and not line.startswith(PREFIX)]
    return done.returncode, (lines[-1].removeprefix(f"{PROG}: ") if lines else "")


def _design_elsewhere(job: tuple[str, bytes | None, list[str]]) -> tuple[int, str, dict[str, bytes]]:
    """On a cluster's worker: design the target (its bytes, or None when it could not be
    read here: then its path, which the command reports) in a temporary folder with the
    outputs the ``options`` name there; the exit code, the last line and the files. The
    target lies there under the path given when that is relative and inside the caller's
    folder (so its report names it as a local run does), else under its file name (which
    its report then gives as its source)."""
    import tempfile

    target, content, options = job
    given = Path(target)
    local = given if not given.is_absolute() and ".." not in given.parts else Path(given.name)
    with tempfile.TemporaryDirectory(prefix="kiri-batch-") as name:
        folder = Path(name)
        if content is not None:
            (folder / local).parent.mkdir(parents=True, exist_ok=True)
            (folder / local).write_bytes(content)
        code, message = _design_one([str(local) if content is not None else target, *options], name)
        made = {path.name: path.read_bytes() for path in folder.iterdir() if code == 0 and path.name in options}
    if local != given:  # the message names the file as the caller gave it
        message = message.replace(f"{local}:", f"{target}:", 1)
    return code, message, made


def _read(target: str) -> bytes | None:
    try:
        return Path(target).read_bytes()
    except OSError:
        return None


def run(args: argparse.Namespace) -> int:
    """Design every target and write the summary; return the exit code."""
    from ..core.forked import cpus
    from .design import build_parser as design_parser

    folder = Path(args.output)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder} is not a folder", parameter="output")
    names = [Path(target).stem for target in args.targets]
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise OutputError(f"two targets would write {repeated[0]}.dxf: give targets of different names",
                          parameter="output")
    for flag in ("-o", "--output", "--report"):  # (--html is the batch's own switch)
        if flag in args.design_options:
            raise OptionError(f"{flag} is the batch's to set: each target's files go to the folder",
                              parameter="output")
    try:  # the design's options, checked once, before any work (its parser says what is wrong)
        design_parser().parse_args([args.targets[0], *args.design_options])
    except SystemExit as stop:
        return int(stop.code or 0)
    folder.mkdir(parents=True, exist_ok=True)

    def outputs(name: str, where: Path | None) -> list[str]:
        files = [("-o", ".dxf"), ("--report", ".json"), *([("--html", ".html")] if args.html else [])]
        return [part for flag, suffix in files
                for part in (flag, f"{name}{suffix}" if where is None else str(where / f"{name}{suffix}"))]

    if args.scheduler is not None:
        from ..cluster import cluster_map

        sent = [(target, _read(target), [*outputs(name, None), *args.design_options])
                for target, name in zip(args.targets, names, strict=True)]
        results = [_written(code, message, made, folder, args.no_clobber)
                   for code, message, made in cluster_map(_design_elsewhere, sent, args.scheduler)]
    else:
        jobs = [[target, *outputs(name, folder), *args.design_options, *(["--no-clobber"] if args.no_clobber else [])]
                for target, name in zip(args.targets, names, strict=True)]
        workers = min(len(jobs), args.jobs or cpus())
        with ThreadPoolExecutor(max_workers=workers) as pool:  # each thread waits on its design's process
            results = list(pool.map(_design_one, jobs))
    rows = [_row(target, name, code, message, folder, args.html)
            for target, name, (code, message) in zip(args.targets, names, results, strict=True)]
    _write_summary(rows, folder)
    failed = sum(1 for row in rows if row["exit_code"] != 0)
    summary = f"batch       {len(rows) - failed} of {len(rows)} targets designed" + (
        f"; {failed} failed (see summary.csv)" if failed else "")
    say_done(summary, [(str(folder / "summary.csv"), "--output"), (str(folder / "index.html"), "--output")],
             args.quiet)
    return SOME_FAILED if failed else 0


def _written(code: int, message: str, made: dict[str, bytes], folder: Path, no_clobber: bool) -> tuple[int, str]:
    """A design done elsewhere: its files written into ``folder`` as one set."""
    from ..io.files import atomic_write, output_set

    try:
        with output_set(no_clobber):
            for name, content in made.items():
                atomic_write(folder / name, lambda temporary, content=content: Path(temporary).write_bytes(content))
    except OutputError as error:
        return EXIT_CODES[OutputError], f"error: {error.render(TERMS)}"
    return code, message


def _row(target: str, name: str, code: int, message: str, folder: Path, html: bool) -> dict[str, object]:
    row: dict[str, object] = dict.fromkeys(COLUMNS, "")
    row.update(target=target, exit_code=code, message=message)
    if code == 0:
        report = json.loads((folder / f"{name}.json").read_text())
        check = report.get("check") or {}
        row.update(eta_x=f"{report['eta_x']:.4f}", eta_y=f"{report['eta_y']:.4f}", eps_re=f"{report['eps_re']:.4f}",
                   n_ribbons=report["n_ribbons"], warnings=len(report.get("warnings") or []),
                   dxf=f"{name}.dxf", report=f"{name}.json",
                   html=f"{name}.html" if html else "")
        if check:
            row.update(to_predicted_rms_percent=f"{100 * check['to_predicted_rms_fraction']:.2f}",
                       to_predicted_max_percent=f"{100 * check['to_predicted_max_fraction']:.2f}")
    return row


def _write_summary(rows: list[dict[str, object]], folder: Path) -> None:
    from ..io.files import atomic_write, output_set

    def csv_file(temporary: str) -> None:
        with open(temporary, "w", newline="", encoding="utf-8") as stream:
            writer = csv.DictWriter(stream, fieldnames=COLUMNS)
            writer.writeheader()
            writer.writerows(rows)

    def cell(row: dict[str, object], column: str) -> str:
        value = escape(str(row[column]))
        return f'<a href="{value}">{value}</a>' if column in ("dxf", "report", "html") and value else value

    table = "\n".join("<tr>" + "".join(f"<td>{cell(row, column)}</td>" for column in COLUMNS) + "</tr>"
                      for row in rows)
    page = ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>kiri-inverse batch</title>\n"
            "<style>td, th {padding: 2px 8px; text-align: left} tr:nth-child(even) {background: #eee}</style>"
            "</head>\n<body><h1>kiri-inverse batch</h1>\n<table>\n<tr>"
            + "".join(f"<th>{escape(column)}</th>" for column in COLUMNS) + f"</tr>\n{table}\n</table>\n</body></html>\n")
    with output_set():
        atomic_write(folder / "summary.csv", csv_file)
        atomic_write(folder / "index.html", lambda temporary: Path(temporary).write_text(page, encoding="utf-8"))

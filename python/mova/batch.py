"""mova-batch: one or more analyses over a cohort of recordings, on a Dask cluster.

    mova-batch MANIFEST_OR_GLOB --analysis tremor[,info,…] --out DIR [--workers N]
               [--scheduler tcp://HOST:PORT] [--resume] [--option [ANALYSIS.]NAME=VALUE …]

The workers call the library in-process (no `mova` subprocess per recording). Each recording's
result is written atomically under DIR/recordings/<id>/ as soon as it is done; the tables
results.csv, results.jsonl, errors.csv and summary.csv are rebuilt from those files at the end.
docs/batch.md describes the manifest, the outputs and --resume.

`import mova` does not import Dask: only this module does, and only when it runs a cluster.
"""
import argparse
import concurrent.futures
import contextlib
import csv
import dataclasses
import glob
import hashlib
import importlib
import importlib.util
import io
import json
import logging
import math
import os
import re
import statistics
import sys
import tempfile
import time
import traceback
import typing
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Tuple

import mova

from ._batch_analyses import (ANALYSES, EXIT_BAD_INPUT, EXIT_FAILURE, EXIT_INTERNAL,
                              MethodFailure, check_read_options)
from ._mova import __version__ as MOVA_VERSION

RECORD_FORMAT = "mova-batch/1"
# Columns that results.csv and errors.csv write themselves; a manifest column of the same
# name is written as manifest_<name>.
_OWN_COLUMNS = ("id", "path", "analysis", "hand", "stage", "exit_class", "error_type", "message")
_INSTALL_DASK = ("mova-batch needs Dask for --workers N >= 1 or --scheduler: scripts/"
                 "install-deps.sh installs it, or `apt-get install python3-dask "
                 "python3-distributed` (pip: dask distributed); --workers 0 runs without it")


class UsageError(Exception):
    """A bad command line, manifest or option: mova-batch exits 2 before any work."""


# --- the plan: recordings, their ids and options ---------------------------------------------


@dataclass(frozen=True)
class Task:
    """One recording and what to do with it; sent to a worker (it must pickle)."""

    id: str
    path: str
    folder: str  # OUT/recordings/<id>
    analyses: Tuple[Tuple[str, str], ...]  # (name, options as canonical JSON)
    read_options: str  # canonical JSON
    resume: bool
    plausibility: bool  # the recording's plausibility warnings in each result (check_plausibility)


@dataclass
class Item:
    """A recording of the manifest with its metadata."""

    id: str
    path: str
    metadata: Dict[str, str]
    task: Task


@dataclass
class Plan:
    items: List[Item]
    metadata_columns: List[str]
    analyses: List[str]
    out: Path


def _canonical(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"))


def recording_id(relative: str) -> str:
    """A folder name for a recording, stable across runs: its path relative to the manifest
    (or the working folder), reduced to safe characters, and a hash of the full relative path
    so that two paths that reduce alike stay apart."""
    digest = hashlib.sha1(relative.encode("utf-8")).hexdigest()[:8]
    name = re.sub(r"[^A-Za-z0-9._-]+", "_", relative).strip("._")
    for suffix in (".csv.gz", ".csv"):
        if name.lower().endswith(suffix):
            name = name[:-len(suffix)]
    return f"{name[-80:] or 'recording'}-{digest}"


def _looks_like_manifest(argument: str) -> bool:
    """A manifest is an existing file whose header row has a `path` column (a recording never
    has one); anything else is a glob of recordings."""
    candidate = Path(argument)
    if not candidate.is_file() or candidate.suffix.lower() not in (".csv", ".txt"):
        return False
    with open(candidate, newline="", encoding="utf-8-sig") as file:
        header: List[str] = next(csv.reader([file.readline()]), [])
    return "path" in [name.strip() for name in header]


Entries = List[Tuple[str, str, Dict[str, str]]]


def read_manifest(argument: str) -> Tuple[Entries, List[str], Path]:
    """The recordings (absolute path, path as given, metadata), the metadata columns and the
    folder the ids are relative to (the manifest's, or the working folder for a glob)."""
    if _looks_like_manifest(argument):
        manifest = Path(argument)
        base = manifest.resolve().parent
        with open(manifest, newline="", encoding="utf-8-sig") as file:
            reader = csv.DictReader(file)
            columns = [name.strip() for name in reader.fieldnames or []]
            reader.fieldnames = columns
            metadata_columns = [name for name in columns if name != "path"]
            entries = []
            for line_number, row in enumerate(reader, start=2):
                if None in row:
                    raise UsageError(f"{manifest}:{line_number}: more cells than the header's "
                                     f"{len(columns)} columns. Fix: quote cells that hold commas")
                given = (row.get("path") or "").strip()
                if not given:
                    raise UsageError(f"{manifest}:{line_number}: the path is empty. Fix: give "
                                     "each recording's path (relative to the manifest's folder)")
                metadata = {name: (row.get(name) or "").strip() for name in metadata_columns}
                entries.append((str(base / given), given, metadata))
        if not entries:
            raise UsageError(f"{manifest}: the manifest lists no recording")
        return entries, metadata_columns, base
    matches = sorted(glob.glob(argument, recursive=True))
    if not matches:
        raise UsageError(f"'{argument}' is neither a manifest (a CSV file with a path column) "
                         "nor a glob that matches any recording. Fix: check the path, and quote "
                         "the glob so that the shell does not expand it")
    return [(str(Path(path).resolve()), path, {}) for path in matches], [], Path.cwd()


def parse_value(text: str) -> Any:
    """An option's value: JSON when it parses (numbers, true/false, null, [..], {..}), else the
    text itself (hands=right, frame=ned)."""
    try:
        return json.loads(text)
    except ValueError:
        return text


def _cli_spelling(analysis: str, name: str, value: Any) -> Tuple[str, Any]:
    """The CLI's spellings that differ from the Python keywords: tremor's hand=right,left and
    band=3:12 / cycles=3:8,10:15 (as --hand, --band, --cycles)."""
    if analysis == "tremor" and name == "hand":
        name = "hands"
    if analysis == "tremor" and name == "band" and isinstance(value, str) and ":" in value:
        low, _, high = value.partition(":")
        try:
            value = [float(low), float(high)]
        except ValueError:
            raise UsageError(f"tremor.band '{value}' is not LOW:HIGH in Hz (e.g. 3:12)") from None
    if analysis == "tremor" and name == "cycles" and isinstance(value, str) and value != "auto":
        try:
            value = [[float(x) for x in part.split(":")] for part in value.split(",")]
        except ValueError:
            raise UsageError(f"tremor.cycles '{value}' is not auto or START:END,… in seconds "
                             "(e.g. 3:8,10:15)") from None
    return name, value


def parse_options(given: List[str], analyses: List[str]
                  ) -> Tuple[Dict[str, Dict[str, Any]], Dict[str, Any]]:
    """--option [ANALYSIS.]NAME=VALUE → the keywords of each analysis, and read_recording's
    (`read.NAME`). An unqualified NAME goes to every analysis run (and to the reader) that has
    it; an option none of them has is an error."""
    per_analysis: Dict[str, Dict[str, Any]] = {name: {} for name in analyses}
    read: Dict[str, Any] = {}
    for text in given:
        key, equals, raw = text.partition("=")
        key = key.strip()
        if not equals or not key:
            raise UsageError(f"--option '{text}' is not NAME=VALUE. Fix: e.g. --option "
                             "tremor.hand=right or --option read.acc_unit=g")
        value = parse_value(raw)
        scope, dot, name = key.rpartition(".")
        if dot and scope != "read" and scope not in analyses:
            raise UsageError(f"--option '{text}': '{scope}' is not an analysis of this batch "
                             f"({', '.join(analyses)}) nor 'read'")
        if scope == "read":
            read[name] = value
            _check(lambda: check_read_options({name: value}), f"--option '{text}'")
        elif scope:
            option, converted = _cli_spelling(scope, name, value)
            per_analysis[scope][option] = converted
            _check(lambda: ANALYSES[scope].check({option: converted}), f"--option '{text}'")
        else:
            taken, refusals = [], []
            for analysis in analyses:
                option, converted = _cli_spelling(analysis, name, value)
                refusal = _refusal(lambda: ANALYSES[analysis].check({option: converted}))
                if refusal is None:
                    per_analysis[analysis][option] = converted
                    taken.append(analysis)
                else:
                    refusals.append(f"{analysis}: {refusal}")
            refusal = _refusal(lambda: check_read_options({name: value}))
            if refusal is None:
                read[name] = value
                taken.append("read")
            else:
                refusals.append(f"read: {refusal}")
            if not taken:
                raise UsageError(f"--option '{text}': no analysis of this batch "
                                 f"({', '.join(analyses)}) nor read_recording takes '{name}' "
                                 f"with this value. They said: {' | '.join(refusals)}")
    for analysis in analyses:  # together, as a combination may be refused
        _check(lambda: ANALYSES[analysis].check(per_analysis[analysis]), f"the {analysis} options")
    _check(lambda: check_read_options(read), "the read options")
    return per_analysis, read


def _refusal(check: Callable[[], None]) -> Optional[str]:
    """The message of the error check raises, or None."""
    try:
        check()
    except (mova.Error, TypeError) as error:
        return str(error)
    return None


def _check(check: Callable[[], None], what: str) -> None:
    try:
        check()
    except (mova.Error, TypeError) as error:
        raise UsageError(f"{what}: {error}") from None


def make_plan(source: str, analyses: List[str], options: List[str], out: Path,
              resume: bool, plausibility: bool = False) -> Plan:
    entries, metadata_columns, base = read_manifest(source)
    per_analysis, read = parse_options(options, analyses)
    items: List[Item] = []
    seen: Dict[str, str] = {}
    checked_hands: Dict[str, str] = {}
    for absolute, given, metadata in entries:
        if absolute in seen:
            raise UsageError(f"{given} is listed twice (also as {seen[absolute]}). Fix: list each "
                             "recording once")
        seen[absolute] = given
        relative = os.path.relpath(absolute, base)
        identifier = recording_id(relative)
        recording_options = {name: dict(value) for name, value in per_analysis.items()}
        # The manifest's hand says who did the task: tremor's hands, unless an option gives it.
        hand = metadata.get("hand", "")
        if hand and "tremor" in recording_options and "hands" not in per_analysis["tremor"]:
            if hand not in checked_hands:
                try:
                    ANALYSES["tremor"].check({"hands": hand})
                except mova.Error as error:
                    raise UsageError(f"{given}: the manifest's hand '{hand}': {error}") from None
                checked_hands[hand] = hand
            recording_options["tremor"]["hands"] = hand
        task = Task(
            id=identifier, path=absolute, folder=str(out.resolve() / "recordings" / identifier),
            analyses=tuple((name, _canonical(recording_options[name])) for name in analyses),
            read_options=_canonical(read), resume=resume,
            plausibility=plausibility or "info" in analyses)
        items.append(Item(identifier, given, metadata, task))
    return Plan(items, metadata_columns, list(analyses), out)


# --- one recording (runs on a worker) ---------------------------------------------------------


def fingerprint(path: str) -> Dict[str, Any]:
    """Size, modification time and SHA-256 of the input (a folder export: of its files)."""
    target = Path(path)
    files = sorted(p for p in target.rglob("*") if p.is_file()) if target.is_dir() else [target]
    digest = hashlib.sha256()
    size = 0
    mtime_ns = 0
    for file in files:
        stat = file.stat()
        size += stat.st_size
        mtime_ns = max(mtime_ns, stat.st_mtime_ns)
        if target.is_dir():
            digest.update(str(file.relative_to(target)).encode("utf-8") + b"\0")
        with open(file, "rb") as stream:
            for block in iter(lambda: stream.read(1 << 20), b""):
                digest.update(block)
    return {"size": size, "mtime_ns": mtime_ns, "sha256": digest.hexdigest()}


def _file_mode() -> int:
    """The mode open() would give a new file (mkstemp's is 0600)."""
    umask = os.umask(0o022)
    os.umask(umask)
    return 0o666 & ~umask


_FILE_MODE = _file_mode()


@contextlib.contextmanager
def atomic_writer(path: Path) -> typing.Iterator[typing.TextIO]:
    """A text file that appears at path, complete, only when the block ends without an error:
    written to a temporary file in the same folder, then os.replace'd. A reader (or a killed
    run) sees the old file or the new one, never half of one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(handle, _FILE_MODE)
        with os.fdopen(handle, "w", encoding="utf-8", newline="") as file:
            yield file
            file.flush()
            os.fsync(file.fileno())
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass
        raise


def write_atomically(path: Path, text: str) -> None:
    with atomic_writer(path) as file:
        file.write(text)


def record_path(folder: str, analysis: str) -> Path:
    return Path(folder) / f"{analysis}.json"


def record_options(task: Task, analysis_options: str) -> Dict[str, Any]:
    """What a record's result depends on besides its input: compared by --resume."""
    return {"read": json.loads(task.read_options), "analysis": json.loads(analysis_options),
            "plausibility": task.plausibility}


def _load_record(path: Path) -> Optional[Dict[str, Any]]:
    try:
        with open(path, encoding="utf-8") as file:
            record = json.load(file)
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) and record.get("format") == RECORD_FORMAT else None


def _error(stage: str, exit_class: int, error: BaseException) -> Dict[str, Any]:
    return {"stage": stage, "exit_class": exit_class, "error_type": type(error).__name__,
            "message": str(error)}


def _classify(error: BaseException) -> int:
    if isinstance(error, MethodFailure):
        return EXIT_FAILURE
    if isinstance(error, (mova.Error, OSError)):
        return EXIT_BAD_INPUT
    return EXIT_INTERNAL


def _up_to_date(record: Optional[Dict[str, Any]], inputs: Optional[Dict[str, Any]],
                options: Dict[str, Any]) -> bool:
    """A record that --resume keeps: same input, options and library version, and not an
    internal error (which may be a bug fixed since, or a worker that died)."""
    return (record is not None and inputs is not None and record.get("input") == inputs
            and record.get("options") == options and record.get("mova_version") == MOVA_VERSION
            and (record.get("error") or {}).get("exit_class") != EXIT_INTERNAL)


def run_task(task: Task) -> Dict[str, str]:
    """Runs the analyses of one recording and writes a record per analysis; returns
    {analysis: 'ok' | 'failed' | 'skipped'}. Never raises for a bad recording: the error is
    the record."""
    outcome: Dict[str, str] = {}
    read_options = json.loads(task.read_options)
    for stale in Path(task.folder).glob(".*.tmp"):  # left by a run killed while writing
        stale.unlink(missing_ok=True)
    inputs: Optional[Dict[str, Any]] = None
    input_error: Optional[OSError] = None
    try:
        inputs = fingerprint(task.path)
    except FileNotFoundError:
        input_error = FileNotFoundError(
            f"{task.path}: no such file or folder. Fix: correct its path in the manifest "
            "(relative to the manifest's folder)")
    except OSError as error:
        input_error = error
    todo: List[Tuple[str, Dict[str, Any], Dict[str, Any]]] = []
    for name, options_json in task.analyses:
        options = record_options(task, options_json)
        if task.resume and _up_to_date(_load_record(record_path(task.folder, name)), inputs,
                                       options):
            outcome[name] = "skipped"
        else:
            todo.append((name, options["analysis"], options))
    if not todo:
        return outcome

    recording = None
    read_error: Optional[Dict[str, Any]] = None
    warnings: List[Any] = []
    if input_error is not None:
        read_error = _error("read", EXIT_BAD_INPUT, input_error)
    else:
        try:
            recording = mova.read_recording(task.path, **read_options)
            if task.plausibility:
                warnings = [warning.to_dict() for warning in mova.check_plausibility(recording)]
        except Exception as error:  # noqa: BLE001 - every error is a row of errors.csv
            read_error = _error("read", _classify(error), error)
            if read_error["exit_class"] == EXIT_INTERNAL:
                read_error["traceback"] = traceback.format_exc()
    for name, analysis_options, options in todo:
        record: Dict[str, Any] = {"format": RECORD_FORMAT, "id": task.id, "path": task.path,
                                  "analysis": name, "input": inputs, "options": options,
                                  "mova_version": MOVA_VERSION, "rows": [], "result": None,
                                  "error": read_error}
        if recording is not None:
            analysis = ANALYSES[name]
            try:
                result = analysis.run(recording, analysis_options, list(warnings))
                record["rows"] = analysis.rows(result)
                record["result"] = result
            except Exception as error:  # noqa: BLE001 - every error is a row of errors.csv
                record["error"] = _error("analysis", _classify(error), error)
                if record["error"]["exit_class"] == EXIT_INTERNAL:
                    record["error"]["traceback"] = traceback.format_exc()
        write_atomically(record_path(task.folder, name), json.dumps(record, allow_nan=False))
        outcome[name] = "failed" if record["error"] else "ok"
    return outcome


def record_lost_task(task: Task, error: BaseException) -> Dict[str, str]:
    """The record of a recording whose task did not return (its worker died every time it
    ran it, e.g. out of memory): an internal error, retried by --resume."""
    outcome = {}
    for name, options_json in task.analyses:
        options = record_options(task, options_json)
        record: Dict[str, Any] = {
            "format": RECORD_FORMAT, "id": task.id, "path": task.path, "analysis": name,
            "input": None, "options": options, "mova_version": MOVA_VERSION, "rows": [],
            "result": None,
            "error": {"stage": "worker", "exit_class": EXIT_INTERNAL,
                      "error_type": type(error).__name__,
                      "message": f"the worker running this recording failed: {error}"}}
        write_atomically(record_path(task.folder, name), json.dumps(record))
        outcome[name] = "failed"
    return outcome


# --- progress -------------------------------------------------------------------------------


class Progress:
    """Recordings done / failed / remaining, rate and ETA: a tqdm bar on a terminal, a plain
    line every few seconds otherwise."""

    def __init__(self, total: int, stream: Any = None, interval_s: float = 5.0) -> None:
        self.total, self.done, self.failed, self.skipped = total, 0, 0, 0
        self.stream = stream or sys.stderr
        self.start = self.last_line = time.monotonic()
        self.interval_s = interval_s
        self.bar: Any = None
        if getattr(self.stream, "isatty", lambda: False)():
            try:
                tqdm = importlib.import_module("tqdm")
            except ImportError:
                pass
            else:
                self.bar = tqdm.tqdm(total=total, file=self.stream, unit="rec",
                                     dynamic_ncols=True)

    def update(self, outcome: Dict[str, str]) -> None:
        self.done += 1
        if "failed" in outcome.values():
            self.failed += 1
        elif outcome and all(state == "skipped" for state in outcome.values()):
            self.skipped += 1
        if self.bar is not None:
            self.bar.set_postfix(failed=self.failed, unchanged=self.skipped, refresh=False)
            self.bar.update(1)
            return
        now = time.monotonic()
        if now - self.last_line >= self.interval_s or self.done == self.total:
            self.last_line = now
            print(self.line(), file=self.stream, flush=True)

    def line(self) -> str:
        elapsed = time.monotonic() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        remaining = self.total - self.done
        eta = f"{remaining / rate:.0f} s" if rate > 0 else "?"
        return (f"mova-batch: {self.done}/{self.total} done ({self.failed} failed, "
                f"{self.skipped} unchanged), {remaining} remaining, {rate:.2f} rec/s, ETA {eta}")

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


# --- engines ----------------------------------------------------------------------------------


def run_serial(tasks: List[Task], progress: Progress) -> Dict[str, Dict[str, str]]:
    """The tasks one after the other, in a thread of this process as a Dask worker runs them:
    the same analyses took twice as long in the main thread (bench/batch_bench.py: 0.25-0.35 s
    against 0.13-0.16 s per 10-minute recording; glibc's main malloc arena against a thread's).
    Ctrl-C stops after the recording in flight."""
    outcomes = {}
    with concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="mova-batch") as thread:
        for task in tasks:
            outcomes[task.id] = thread.submit(run_task, task).result()
            progress.update(outcomes[task.id])
    return outcomes


def _dashboard_possible() -> bool:
    return importlib.util.find_spec("bokeh") is not None


def _distributed() -> Any:
    """The module distributed (Dask's cluster), imported only when a cluster is used."""
    return importlib.import_module("distributed")


@dataclass
class Cluster:
    """A Dask client, on a local cluster this process started or on an existing scheduler."""

    client: Any
    local: Any  # the LocalCluster, or None
    description: str

    def close(self) -> None:
        self.client.close(timeout=30)
        if self.local is not None:
            self.local.close(timeout=30)


# The environment Dask's nanny gives the worker processes it starts, less MALLOC_TRIM_THRESHOLD_:
# setting it turns off glibc's dynamic mmap threshold, so that every array of more than 128 KiB
# is mmap'd and unmapped afresh, which made a 10-minute tremor analysis 3.7 times slower (0.86 s
# against 0.23 s, bench/batch_bench.py).
_SLOW_MALLOC = "MALLOC_TRIM_THRESHOLD_"


def _worker_environment() -> Dict[str, Any]:
    dask = importlib.import_module("dask")
    environment = dict(dask.config.get("distributed.nanny.pre-spawn-environ", default={}))
    environment.pop(_SLOW_MALLOC, None)
    return environment


def _slow_malloc() -> bool:
    return _SLOW_MALLOC in os.environ


def start_cluster(workers: int, scheduler: Optional[str], memory_limit: str) -> Cluster:
    """A local cluster of single-threaded worker processes (each analysis is single-threaded
    C++ that releases the GIL; processes keep one recording's memory apart from another's),
    or a client of the cluster at scheduler."""
    distributed = _distributed()
    if scheduler:
        client = distributed.Client(scheduler, timeout="20s")
        count = len(client.scheduler_info()["workers"])
        description = f"scheduler {scheduler} with {count} workers"
        slow = sum(client.run(_slow_malloc).values()) if count else 0
        if slow:
            description += (f"; {slow} of them run with {_SLOW_MALLOC} set (by a nanny), which "
                            "slows the analyses down several times: start them with "
                            "--no-nanny (docs/batch.md)")
        return Cluster(client, None, description)
    dask = importlib.import_module("dask")
    with dask.config.set({"distributed.nanny.pre-spawn-environ": _worker_environment()}):
        local = distributed.LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, memory_limit=memory_limit,
            silence_logs=logging.ERROR,
            dashboard_address=":0" if _dashboard_possible() else None)
    client = distributed.Client(local, timeout="20s")
    limits = {info["memory_limit"] for info in client.scheduler_info()["workers"].values()}
    limit = ", ".join(f"{value / 2**30:.1f} GiB" for value in sorted(limits)) or "none"
    return Cluster(client, local, f"local cluster of {workers} single-threaded worker processes, "
                                  f"memory limit {limit} each")


def run_on_cluster(cluster: Cluster, tasks: List[Task],
                   progress: Progress) -> Dict[str, Dict[str, str]]:
    """Each task on a worker, as they become free; a worker that dies has its recording run
    again on another (Dask's allowed-failures), and a recording that kills every worker it
    runs on gets an error record (internal error, retried by --resume)."""
    distributed = _distributed()
    client = cluster.client
    run = uuid.uuid4().hex[:8]
    futures = {client.submit(run_task, task, key=f"mova-batch-{run}-{task.id}", pure=False): task
               for task in tasks}
    outcomes: Dict[str, Dict[str, str]] = {}
    for future in distributed.as_completed(futures):
        task = futures[future]
        try:
            outcomes[task.id] = future.result()
        except Exception as error:  # noqa: BLE001 - KilledWorker, a lost connection, …
            outcomes[task.id] = record_lost_task(task, error)
        future.release()
        progress.update(outcomes[task.id])
    return outcomes


def run_dask(tasks: List[Task], progress: Progress, workers: int, scheduler: Optional[str],
             memory_limit: str, say: Callable[[str], None]) -> Dict[str, Dict[str, str]]:
    cluster = start_cluster(workers, scheduler, memory_limit)
    try:
        say(cluster.description)
        link = cluster.client.dashboard_link if _dashboard_possible() else None
        say(f"dashboard: {link}" if link else
            "no dashboard (it needs bokeh: apt-get install python3-bokeh)")
        return run_on_cluster(cluster, tasks, progress)
    finally:
        cluster.close()


# --- the tables -------------------------------------------------------------------------------


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    return str(value)


def _csv_text(columns: List[str], rows: List[Dict[str, Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([_cell(row.get(column)) for column in columns])
    return buffer.getvalue()


def _metadata_names(columns: List[str]) -> Dict[str, str]:
    return {name: (f"manifest_{name}" if name in _OWN_COLUMNS else name) for name in columns}


@dataclass
class Tables:
    results: List[Dict[str, Any]] = dataclasses.field(default_factory=list)
    result_columns: List[str] = dataclasses.field(default_factory=list)
    errors: List[Dict[str, Any]] = dataclasses.field(default_factory=list)
    missing: List[str] = dataclasses.field(default_factory=list)


def collect(plan: Plan, jsonl: Optional[typing.TextIO] = None) -> Tables:
    """The rows of the tables, from the records on disk, in the manifest's order; the lines of
    results.jsonl go straight to jsonl (they hold the full results: too big to keep)."""
    tables = Tables()
    names = _metadata_names(plan.metadata_columns)
    head = ["id", "path", *names.values(), "analysis", "hand"]
    headline: List[str] = []
    for item in plan.items:
        meta = {names[k]: v for k, v in item.metadata.items()}
        for name, options_json in item.task.analyses:
            record = _load_record(record_path(item.task.folder, name))
            options = record_options(item.task, options_json)
            if record is None or record.get("options") != options:
                tables.missing.append(f"{item.path} ({name})")
                continue
            base = {"id": item.id, "path": item.path, **meta, "analysis": name}
            if record["error"]:
                tables.errors.append({**base, **{k: record["error"][k] for k in
                                                 ("stage", "exit_class", "error_type",
                                                  "message")}})
                continue
            for row in record["rows"]:
                full = {**base, **row}
                tables.results.append(full)
                headline.extend(k for k in row if k != "hand" and k not in headline)
                if jsonl is not None:
                    jsonl.write(json.dumps({**full, "result": record["result"]},
                                           allow_nan=False) + "\n")
    tables.result_columns = head + headline
    return tables


def _number(value: Any) -> Optional[float]:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if math.isfinite(value) else None


def summary_rows(plan: Plan, tables: Tables) -> Tuple[List[str], List[Dict[str, Any]]]:
    """Per subject, analysis, hand and headline number: its value over the sessions, ordered
    by date then session, with each session's value (and interval, where there is one)."""
    names = _metadata_names(plan.metadata_columns)
    subject_key, session_key, date_key = (names.get(k) for k in ("subject", "session", "date"))
    groups: Dict[Tuple[str, str, str], List[Dict[str, Any]]] = {}
    for index, row in enumerate(tables.results):
        subject = row.get(subject_key, "") if subject_key else ""
        groups.setdefault((subject, row["analysis"], row["hand"]), []).append(
            {**row, "_order": index})
    columns = ["subject", "analysis", "hand", "metric", "recordings", "mean", "std", "min", "max",
               "first", "last", "change", "sessions"]
    out: List[Dict[str, Any]] = []
    for (subject, analysis, hand), rows in groups.items():
        rows.sort(key=lambda r: (r.get(date_key, "") if date_key else "",
                                 r.get(session_key, "") if session_key else "", r["_order"]))
        metrics = [k for k in rows[0] if k not in ("_order", "id", "path", "analysis", "hand")
                   and k not in names.values() and not k.endswith(("_low", "_high"))]
        for metric in metrics:
            values = [(r, _number(r.get(metric))) for r in rows]
            known = [(r, v) for r, v in values if v is not None]
            if not known:
                continue
            numbers = [v for _, v in known]
            sessions = []
            for r, v in known:
                label = " ".join(part for part in (
                    r.get(session_key, "") if session_key else "",
                    r.get(date_key, "") if date_key else "") if part) or r["id"]
                low, high = _number(r.get(f"{metric}_low")), _number(r.get(f"{metric}_high"))
                interval = f" [{low:.4g}, {high:.4g}]" if low is not None and high is not None \
                    else ""
                sessions.append(f"{label}: {v:.4g}{interval}")
            out.append({
                "subject": subject, "analysis": analysis, "hand": hand, "metric": metric,
                "recordings": len(numbers), "mean": statistics.fmean(numbers),
                "std": statistics.stdev(numbers) if len(numbers) > 1 else None,
                "min": min(numbers), "max": max(numbers), "first": numbers[0],
                "last": numbers[-1], "change": numbers[-1] - numbers[0],
                "sessions": "; ".join(sessions)})
    return columns, out


def write_tables(plan: Plan) -> Tables:
    """results.csv, results.jsonl, errors.csv and summary.csv, each written atomically."""
    out = plan.out
    with atomic_writer(out / "results.jsonl") as jsonl:
        tables = collect(plan, jsonl)
    write_atomically(out / "results.csv", _csv_text(tables.result_columns, tables.results))
    names = _metadata_names(plan.metadata_columns)
    error_columns = ["id", "path", *names.values(), "analysis", "stage", "exit_class",
                     "error_type", "message"]
    write_atomically(out / "errors.csv", _csv_text(error_columns, tables.errors))
    columns, rows = summary_rows(plan, tables)
    write_atomically(out / "summary.csv", _csv_text(columns, rows))
    return tables


# --- the command ------------------------------------------------------------------------------


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mova-batch",
        description="Run mova's analyses over many recordings (a manifest or a glob), on a "
                    "local Dask cluster or an existing one. See docs/batch.md.",
        epilog="Exit codes: 0 every recording analysed; 1 some recordings failed (errors.csv "
               "says why); 2 bad command line, manifest or option (nothing was run); 3 an "
               "internal error, or a worker that died on a recording (errors.csv).")
    parser.add_argument("source", metavar="MANIFEST_OR_GLOB",
                        help="a CSV manifest with a path column (and metadata columns such as "
                             "subject,session,date,hand,label), or a quoted glob of recordings")
    parser.add_argument("--analysis", required=True, metavar="NAME[,NAME…]",
                        help=f"analyses to run: {', '.join(ANALYSES)}")
    parser.add_argument("--out", required=True, type=Path, metavar="DIR",
                        help="output folder (results.csv, results.jsonl, errors.csv, "
                             "summary.csv, recordings/<id>/)")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="worker processes of the local cluster (default: one per core); "
                             "0 runs in this process, without Dask")
    parser.add_argument("--scheduler", metavar="ADDR",
                        help="run on an existing Dask cluster, e.g. tcp://127.0.0.1:8786")
    parser.add_argument("--memory-limit", default="auto", metavar="BYTES",
                        help="memory limit of each local worker, e.g. 2GiB (default auto: the "
                             "machine's memory shared among the workers)")
    parser.add_argument("--resume", action="store_true",
                        help="skip recordings whose results exist for the same input and options")
    parser.add_argument("--option", action="append", default=[], metavar="[ANALYSIS.]NAME=VALUE",
                        help="an option of an analysis (tremor.hand=right, orient.frame=ned) or "
                             "of the reader (read.acc_unit=g); VALUE is JSON or text")
    parser.add_argument("--plausibility", action="store_true",
                        help="add the recording's plausibility warnings (units, bias; as `mova "
                             "info`) to every result; always on with the info analysis")
    parser.add_argument("--quiet", action="store_true", help="no progress, only the summary")
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    args = _parser().parse_args(argv)

    def say(message: str) -> None:
        print(f"mova-batch: {message}", file=sys.stderr, flush=True)

    analyses = [name.strip() for name in args.analysis.split(",") if name.strip()]
    try:
        unknown = [name for name in analyses if name not in ANALYSES]
        if unknown or not analyses:
            raise UsageError(f"unknown analysis '{unknown[0] if unknown else ''}'; valid: "
                             f"{', '.join(ANALYSES)}")
        if len(set(analyses)) != len(analyses):
            raise UsageError(f"--analysis {args.analysis} names an analysis twice")
        if args.workers is not None and args.workers < 0:
            raise UsageError(f"--workers {args.workers}: give 0 (no Dask) or more")
        if args.scheduler and args.workers is not None:
            raise UsageError("--scheduler runs on that cluster's workers: drop --workers")
        if args.out.exists() and not args.out.is_dir():
            raise UsageError(f"--out {args.out} is a file, not a folder")
        plan = make_plan(args.source, analyses, args.option, args.out, args.resume,
                         args.plausibility)
    except UsageError as error:
        say(f"error: {error}")
        return EXIT_BAD_INPUT
    workers = (os.cpu_count() or 1) if args.workers is None else args.workers
    if workers > 0 or args.scheduler:
        try:
            _distributed()
        except ImportError:
            say(f"error: {_INSTALL_DASK}")
            return EXIT_BAD_INPUT
    tasks = [item.task for item in plan.items]
    say(f"{len(tasks)} recordings × {', '.join(analyses)} → {plan.out}"
        + (" (resuming)" if args.resume else ""))
    progress = Progress(len(tasks), stream=open(os.devnull, "w") if args.quiet else None)
    start = time.monotonic()
    interrupted = False
    try:
        if workers == 0 and not args.scheduler:
            outcomes = run_serial(tasks, progress)
        else:
            outcomes = run_dask(tasks, progress, workers, args.scheduler, args.memory_limit, say)
    except KeyboardInterrupt:
        interrupted = True
        outcomes = {}
    except OSError as error:  # the scheduler cannot be reached, …
        progress.close()
        say(f"error: {error}")
        return EXIT_BAD_INPUT
    progress.close()
    elapsed = time.monotonic() - start
    tables = write_tables(plan)
    states = [state for outcome in outcomes.values() for state in outcome.values()]
    say(f"{states.count('ok')} analysed, {states.count('skipped')} unchanged, "
        f"{states.count('failed')} failed in {elapsed:.1f} s; {len(tables.results)} result rows, "
        f"{len(tables.errors)} error rows in {plan.out}")
    if interrupted or tables.missing:
        say(f"{len(tables.missing)} recording analyses have no result yet: run again with "
            "--resume")
        return 130 if interrupted else EXIT_INTERNAL
    if any(error["exit_class"] == EXIT_INTERNAL for error in tables.errors):
        say("some recordings failed with an internal error (exit class 3 in errors.csv): please "
            "report it, with the traceback in the recording's record")
        return EXIT_INTERNAL
    return EXIT_FAILURE if tables.errors else 0


if __name__ == "__main__":
    # `python -m mova.batch`: the functions sent to the workers must be mova.batch's, which they
    # import, not this __main__ module's (which cloudpickle would send by value with each task).
    from mova.batch import main as _main

    sys.exit(_main())

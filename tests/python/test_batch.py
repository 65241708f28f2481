"""mova-batch (python/mova/batch.py, docs/batch.md): a cohort of simulated phone recordings of
Paper IV's task, a few of them broken, through the batch serially, on a Dask cluster of local
processes that loses a worker mid-run, and resumed after the client itself was killed.

The reference for every number is the library called directly on the same file
(mova.analyse_tremor(mova.read_recording(path)).to_dict(), the `mova tremor --json` numbers),
and for a cluster run the serial run of the same manifest: the tables must be identical, byte
for byte. Every subprocess and wait has a timeout; everything listens on 127.0.0.1 only.
"""
import csv
import json
import os
import re
import signal
import socket
import statistics
import subprocess
import sys
import time
from pathlib import Path

import pytest

import mova
from mova import batch

RECORDINGS = 24
BAD = {"truncated": 5, "missing-column": 12, "nan-time": 19}  # kind: its index in the manifest
# 20 000 bootstrap resamples (of the default 1000) make a recording take ~0.1 s: long enough to
# kill a worker or the client while the batch runs, short enough for the serial reference.
BOOTSTRAP = 20000
SLOW = ["--option", f"tremor.bootstrap={BOOTSTRAP}"]
TIMEOUT_S = 60


def _python_env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(Path(mova.__file__).resolve().parents[1])
    return env


def _broken(kind, good_text):
    """A good recording's text, broken as recordings break in practice."""
    lines = good_text.splitlines(True)
    if kind == "truncated":  # the copy stopped in the middle of a row
        half = good_text[:len(good_text) // 2]
        return half[:half.rfind(",") + 3]
    if kind == "missing-column":
        header = lines[0].rstrip("\n").split(",")
        drop = header.index("gyr_z_rad_s")
        return "".join(",".join(c for i, c in enumerate(line.rstrip("\n").split(","))
                                if i != drop) + "\n" for line in lines)
    fields = lines[100].split(",")  # nan-time
    fields[0] = "nan"
    lines[100] = ",".join(fields)
    return "".join(lines)


@pytest.fixture(scope="module")
def cohort(tmp_path_factory):
    """24 recordings of 8 subjects × 3 sessions (21 good, 3 broken) and their manifest, whose
    hand column (right,left or left,right: who did which block of cycles) is the order in
    which the simulated subject used the hands."""
    folder = tmp_path_factory.mktemp("cohort")
    rows = []
    for index in range(RECORDINGS):
        subject, session = f"P{index // 3 + 1:02d}", index % 3 + 1
        hands = ["right", "left"] if index % 2 == 0 else ["left", "right"]
        simulation = mova.simulate_phone_task(seed=index + 1, noise_seed=index + 101,
                                              hand_order=hands)
        path = folder / "data" / subject / f"session{session}.csv"
        path.parent.mkdir(parents=True, exist_ok=True)
        mova.write_recording_csv(path, simulation["recording"])
        kind = next((k for k, i in BAD.items() if i == index), None)
        if kind:
            path.write_text(_broken(kind, path.read_text()))
        rows.append({"path": str(path.relative_to(folder)), "subject": subject,
                     "session": str(session), "date": f"2024-0{session}-15",
                     "hand": ",".join(hands), "label": kind or "ok"})
    manifest = folder / "manifest.csv"
    with open(manifest, "w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return manifest, rows


@pytest.fixture(scope="module")
def serial(cohort, tmp_path_factory):
    """The reference: the whole manifest run in this process, without Dask."""
    manifest, _ = cohort
    out = tmp_path_factory.mktemp("serial")
    code = batch.main([str(manifest), "--analysis", "tremor", "--out", str(out), "--workers",
                       "0", "--quiet", *SLOW])
    return out, code


def _table(path):
    with open(path, newline="") as file:
        return list(csv.DictReader(file))


def _records(out):
    return sorted((out / "recordings").glob("*/*.json"))


def _run_batch(*args, timeout=TIMEOUT_S):
    return subprocess.run([sys.executable, "-m", "mova.batch", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, env=_python_env())


def test_serial_batch_gives_the_library_s_numbers_and_an_error_row_per_broken_file(cohort, serial):
    manifest, rows = cohort
    out, code = serial
    assert code == 1  # some recordings failed (errors.csv says which)
    results, errors = _table(out / "results.csv"), _table(out / "errors.csv")

    assert {e["label"] for e in errors} == set(BAD) and len(errors) == len(BAD)
    expected = {"truncated": "the line has 2 fields, the header has 10",
                "missing-column": "column gyr_z is missing",
                "nan-time": "non-finite time stamp (nan)"}
    for error in errors:
        assert error["exit_class"] == "2" and error["stage"] == "read"
        assert expected[error["label"]] in error["message"]
        assert error["path"] in error["message"]  # where: the file (and its line)

    for index, row in enumerate(rows):
        mine = [r for r in results if r["path"] == row["path"]]
        if row["label"] != "ok" or index % 4:  # the library itself on a quarter of them
            assert bool(mine) == (row["label"] == "ok")
            continue
        # the manifest's hand column is tremor's hands: a row per hand (as the JSON orders
        # them), then all pooled
        assert [r["hand"] for r in mine] == sorted(row["hand"].split(",")) + ["all"]
        assert all(r["subject"] == row["subject"] and r["manifest_hand"] == row["hand"]
                   for r in mine)
        direct = mova.analyse_tremor(mova.read_recording(manifest.parent / row["path"]),
                                     hands=row["hand"], bootstrap=BOOTSTRAP).to_dict()
        for r in mine:
            severity = direct if r["hand"] == "all" else direct["hands"][r["hand"]]
            assert float(r["d_mean_mm"]) == severity["d_mean_mm"]
            assert [float(r["d_mean_mm_low"]), float(r["d_mean_mm_high"])] == \
                severity["d_mean_mm_ci"]
            assert float(r["d_95_mm"]) == severity["d_95_mm"]
            assert int(r["cycles"]) == severity["cycles_analysed"] == (3 if r["hand"] != "all"
                                                                       else 6)
    lines = (out / "results.jsonl").read_text().splitlines()
    assert len(lines) == len(results)
    first = json.loads(lines[0])
    assert first["d_mean_mm"] == float(results[0]["d_mean_mm"])
    assert first["result"]["band_hz"] == [3.0, 12.0] and "spectral" in first["result"]


def test_summary_gives_each_subject_s_sessions_in_date_order(cohort, serial):
    _, rows = cohort
    out, _ = serial
    results = _table(out / "results.csv")
    summary = {(s["subject"], s["hand"], s["metric"]): s for s in _table(out / "summary.csv")}
    # P01: sessions 1-3, all good; P02 lost session 3 (index 5, truncated)
    for subject, sessions in (("P01", 3), ("P02", 2)):
        mine = sorted((r for r in results if r["subject"] == subject and r["hand"] == "right"),
                      key=lambda r: r["date"])
        line = summary[(subject, "right", "d_mean_mm")]
        values = [float(r["d_mean_mm"]) for r in mine]
        assert int(line["recordings"]) == sessions == len(values)
        assert float(line["mean"]) == pytest.approx(statistics.fmean(values), rel=1e-12)
        assert float(line["first"]) == values[0] and float(line["last"]) == values[-1]
        parts = line["sessions"].split("; ")
        assert [p.split(":")[0] for p in parts] == [f"{r['session']} {r['date']}" for r in mine]
        low, high = float(mine[0]["d_mean_mm_low"]), float(mine[0]["d_mean_mm_high"])
        assert f"[{low:.4g}, {high:.4g}]" in parts[0]


@pytest.mark.parametrize("option, says", [
    ("tremor.bogus=1", "unknown option 'bogus' of TremorOptions"),
    ("tremor.hand=rigth", "unknown hand 'rigth'"),
    ("tremor.bootstrap=5", "bootstrap must be >= 10"),
    ("frobnicate=1", "nor read_recording takes 'frobnicate'"),
    ("orient.frame=ned", "'orient' is not an analysis of this batch"),
    ("read.acc_units=g", "unknown option 'acc_units' of ReadOptions"),
])
def test_a_bad_option_is_refused_before_any_work(cohort, tmp_path, option, says):
    manifest, _ = cohort
    out = tmp_path / "out"
    result = _run_batch(manifest, "--analysis", "tremor", "--out", out, "--workers", "0",
                        "--option", option)
    assert result.returncode == 2, result.stderr
    assert says in result.stderr and option in result.stderr
    assert not out.exists()  # nothing was run


def test_options_reach_the_library_in_the_cli_s_spelling(cohort, tmp_path):
    manifest, rows = cohort
    small = tmp_path / "small.csv"
    small.write_text("path,subject\n" + f"{manifest.parent / rows[0]['path']},P01\n")
    out = tmp_path / "out"
    code = batch.main([str(small), "--analysis", "tremor,info", "--out", str(out), "--workers",
                       "0", "--quiet", "--option", "hand=right", "--option", "band=4:10",
                       "--option", "state_radius_mm=1.0"])
    assert code == 0
    results = _table(out / "results.csv")
    tremor = [r for r in results if r["analysis"] == "tremor"]
    assert [r["hand"] for r in tremor] == ["right"] and tremor[0]["state_radius_mm"] == "1.0"
    record = json.loads((out / "recordings" / results[0]["id"] / "tremor.json").read_text())
    assert record["result"]["band_hz"] == [4.0, 10.0]
    direct = mova.analyse_tremor(mova.read_recording(manifest.parent / rows[0]["path"]),
                                 hands="right", band=(4, 10), state_radius_mm=1.0)
    assert float(tremor[0]["d_mean_mm"]) == direct["all"]["d_mean_mm"]
    info = [r for r in results if r["analysis"] == "info"]
    rec = mova.read_recording(manifest.parent / rows[0]["path"])
    assert int(info[0]["samples"]) == len(rec.t_s) and info[0]["regular"] == "true"


def test_a_method_failure_is_exit_class_1_and_a_missing_file_class_2(tmp_path):
    """Paper II's joint centre: the two-link scenario determines it (the simulator's truth
    r1 = (0.334, 0, 0.028) m, r2 = (-0.325, 0, 0.028) m), the swing in one plane does not
    (mova joint exits 1 for it); a path that does not exist is bad input (exit 2)."""
    for scenario in ("two-link", "two-link-swing"):
        mova.write_recording_csv(tmp_path / f"{scenario}.csv", mova.simulate(scenario)["recording"])
    manifest = tmp_path / "joint.csv"
    manifest.write_text("path,subject\ntwo-link.csv,A\ntwo-link-swing.csv,B\nnot-there.csv,C\n")
    out = tmp_path / "out"
    assert batch.main([str(manifest), "--analysis", "joint", "--out", str(out), "--workers", "0",
                       "--quiet"]) == 1
    (row,) = _table(out / "results.csv")
    assert row["subject"] == "A" and row["converged"] == "true"
    for name, truth in (("r1", (0.334, 0.0, 0.028)), ("r2", (-0.325, 0.0, 0.028))):
        for axis, value in zip("xyz", truth):
            assert float(row[f"{name}_{axis}_m"]) == pytest.approx(value, abs=0.005)
    swing, missing = _table(out / "errors.csv")
    assert (swing["subject"], swing["stage"], swing["exit_class"]) == ("B", "analysis", "1")
    assert "not determined by this motion" in swing["message"]
    assert (missing["subject"], missing["stage"], missing["exit_class"]) == ("C", "read", "2")
    assert "not-there.csv: no such file or folder" in missing["message"]


def test_resume_redoes_only_changed_inputs_and_options(cohort, tmp_path):
    manifest, rows = cohort
    data = tmp_path / "data"
    data.mkdir()
    for row in rows[:3]:
        (data / f"s{row['session']}.csv").write_bytes((manifest.parent / row["path"]).read_bytes())
    pattern = str(data / "*.csv")
    out = tmp_path / "out"
    arguments = [pattern, "--analysis", "tremor", "--out", str(out), "--workers", "0", "--quiet"]
    assert batch.main(arguments) == 0

    def stamps():
        return {p.name + p.parent.name: (p.stat().st_ino, p.stat().st_mtime_ns)
                for p in _records(out)}

    before = stamps()
    assert len(before) == 3
    assert batch.main(arguments + ["--resume"]) == 0
    assert stamps() == before  # nothing recomputed

    changed = data / "s2.csv"
    changed.write_bytes(changed.read_bytes())  # the same bytes, a new mtime
    os.utime(changed, ns=(time.time_ns(), time.time_ns() + 10**9))
    assert batch.main(arguments + ["--resume"]) == 0
    after = stamps()
    redone = {k for k in after if after[k] != before[k]}
    assert len(redone) == 1 and "s2" in next(iter(redone))

    assert batch.main(arguments + ["--resume", "--option", "tremor.hand=left"]) == 0
    assert all(stamps()[k] != after[k] for k in after)  # new options: all recomputed
    assert {r["hand"] for r in _table(out / "results.csv")} == {"left"}


# ---- a Dask cluster of local processes ------------------------------------------------------


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait(condition, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")


def _stop(process):
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGKILL)
    process.wait(timeout=10)


@pytest.fixture()
def cluster(tmp_path):
    """dask-scheduler and two dask-worker processes (one thread each, no nanny: a killed
    worker stays dead) on 127.0.0.1."""
    distributed = pytest.importorskip("distributed")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    logs = tmp_path / "logs"
    logs.mkdir()
    processes = []

    def start(name, *command):
        log = open(logs / f"{name}.log", "w")
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=_python_env(),
                                   cwd=tmp_path, start_new_session=True)
        processes.append(process)
        return process

    try:
        start("scheduler", "dask-scheduler", "--host", "127.0.0.1", "--port", str(port),
              "--no-dashboard")
        workers = [start(f"worker{i}", "dask-worker", address, "--nthreads", "1", "--no-nanny",
                         "--no-dashboard", "--memory-limit", "0", "--host", "127.0.0.1",
                         "--local-directory", str(tmp_path / f"w{i}"), "--name", f"w{i}")
                   for i in (1, 2)]
        with distributed.Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=30)
        yield address, workers
    finally:
        for process in processes:
            _stop(process)


def _one_row_each(out, rows):
    """Each recording has its result rows (one per hand) or exactly one error row."""
    results, errors = _table(out / "results.csv"), _table(out / "errors.csv")
    for row in rows:
        mine = [r["hand"] for r in results if r["path"] == row["path"]]
        failed = [e for e in errors if e["path"] == row["path"]]
        if row["label"] == "ok":
            assert mine == sorted(row["hand"].split(",")) + ["all"] and not failed
        else:
            assert not mine and len(failed) == 1


def test_cluster_run_survives_a_killed_worker_and_resumes_after_a_killed_client(
        cohort, serial, cluster, tmp_path):
    manifest, rows = cohort
    reference, _ = serial
    address, workers = cluster

    # 1. A worker killed in the middle: its recording runs again on the other one.
    out = tmp_path / "killed-worker"
    client = subprocess.Popen(
        [sys.executable, "-m", "mova.batch", str(manifest), "--analysis", "tremor", "--out",
         str(out), "--scheduler", address, *SLOW], stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True, env=_python_env())
    try:
        _wait(lambda: len(_records(out)) >= 4, TIMEOUT_S, "4 recordings done")
        os.kill(workers[0].pid, signal.SIGKILL)
        done_at_kill = len(_records(out))
        _, stderr = client.communicate(timeout=TIMEOUT_S)
    finally:
        if client.poll() is None:
            client.kill()
            client.wait(timeout=10)
    assert done_at_kill < RECORDINGS, "the batch ended before the worker was killed"
    assert client.returncode == 1, stderr  # the three broken recordings
    assert workers[0].wait(timeout=10) == -signal.SIGKILL
    _one_row_each(out, rows)
    for table in ("results.csv", "errors.csv", "summary.csv", "results.jsonl"):
        assert (out / table).read_bytes() == (reference / table).read_bytes(), table

    # 2. The client killed in the middle, then --resume: only what was missing is computed.
    out = tmp_path / "killed-client"
    client = subprocess.Popen(
        [sys.executable, "-m", "mova.batch", str(manifest), "--analysis", "tremor", "--out",
         str(out), "--scheduler", address, *SLOW], stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL, env=_python_env())
    try:
        _wait(lambda: len(_records(out)) >= 3, TIMEOUT_S, "3 recordings done")
        client.kill()
        client.wait(timeout=10)
    finally:
        if client.poll() is None:
            client.kill()
    # The task the worker was running when the client died still completes: wait for quiet.
    counts = []
    _wait(lambda: counts.append(len(_records(out))) or (len(counts) > 20 and
                                                         counts[-1] == counts[-21]),
          TIMEOUT_S, "the worker to finish its recording")
    before = {p: (p.stat().st_ino, p.stat().st_mtime_ns) for p in _records(out)}
    assert 3 <= len(before) < RECORDINGS
    assert not (out / "results.csv").exists()  # a killed client writes no half table

    resumed = _run_batch(manifest, "--analysis", "tremor", "--out", out, "--scheduler",
                         address, "--resume", *SLOW)
    assert resumed.returncode == 1, resumed.stderr
    counts = re.search(r"(\d+) analysed, (\d+) unchanged, (\d+) failed", resumed.stderr)
    assert counts, resumed.stderr
    analysed, unchanged, failed = map(int, counts.groups())
    assert unchanged == len(before) and analysed + failed == RECORDINGS - len(before)
    for path, stamp in before.items():
        assert (path.stat().st_ino, path.stat().st_mtime_ns) == stamp, path
    assert len(_records(out)) == RECORDINGS
    _one_row_each(out, rows)
    for table in ("results.csv", "errors.csv", "summary.csv"):
        assert (out / table).read_bytes() == (reference / table).read_bytes(), table


# ---- the package ------------------------------------------------------------------------------


def test_import_mova_does_not_import_dask():
    code = "import sys, mova; print(sorted(m for m in sys.modules if m.split('.')[0] in " \
           "('dask', 'distributed', 'tqdm')))"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=TIMEOUT_S, env=_python_env())
    assert result.returncode == 0 and result.stdout.strip() == "[]", result.stderr


def test_without_dask_it_says_how_to_install_it(cohort, tmp_path):
    manifest, _ = cohort
    code = ("import sys; sys.modules['distributed'] = None; sys.modules['dask'] = None\n"
            "from mova import batch\n"
            f"sys.exit(batch.main([{str(manifest)!r}, '--analysis', 'tremor', '--out', "
            f"{str(tmp_path / 'out')!r}, '--workers', '2']))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=TIMEOUT_S, env=_python_env())
    assert result.returncode == 2, result.stderr
    assert "python3-distributed" in result.stderr and "--workers 0" in result.stderr
    assert not (tmp_path / "out").exists()


def test_python_m_mova_batch_and_the_console_script():
    result = _run_batch("--help")
    assert result.returncode == 0 and "MANIFEST_OR_GLOB" in result.stdout
    if os.environ.get("MOVA_TEST_INSTALLED") == "1":  # scripts/test.sh's venv
        script = Path(sys.executable).parent / "mova-batch"
        result = subprocess.run([str(script), "--help"], capture_output=True, text=True,
                                timeout=TIMEOUT_S)
        assert result.returncode == 0 and "--scheduler" in result.stdout, result.stderr

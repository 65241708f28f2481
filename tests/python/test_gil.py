"""The long calls release the GIL (issue 19, part 4): two calls in two Python threads overlap, so
that they take less than 1.6 times one call (with the GIL held they would take 2 times).

Each case is sized so that one call takes about 0.3-1 s on this project's machines. The best of
5 tries is taken, so that one scheduler hiccup does not fail the test; it needs two free cores
(other processes busy on them make two calls take 2× one, GIL or not), and is skipped with
fewer, or when MOVA_SKIP_TIMING_TESTS=1.

test_python_runs_during_the_call checks the release itself, whatever the load: while one call
runs in a thread, a Python loop in the main thread keeps counting at a good part of its rate
alone; with the GIL held it would stop for the whole call."""
import os
import threading
import time
import types

import pytest

import mova

pytestmark = [
    pytest.mark.skipif((os.cpu_count() or 1) < 2,
                       reason="needs two cores to see two threads overlap"),
    pytest.mark.skipif(os.environ.get("MOVA_SKIP_TIMING_TESTS") == "1",
                       reason="MOVA_SKIP_TIMING_TESTS=1: timing tests skipped"),
]


def tremor_call():
    sim = mova.simulate("phone-to-ear", seed=3)
    rec = types.SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=sim["gyr"], mag=sim["mag"])
    # The bootstrap over cycles dominates: 2e5 resamples take ~0.4 s.
    return lambda: mova.analyse_tremor(rec, bootstrap=200000)


def calibration_call():
    sim = mova.simulate("poses", seed=2, rate_hz=400.0)  # 4× the samples: ~0.45 s
    rec = types.SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=sim["gyr"])
    return lambda: mova.calibrate_accelerometer(rec)


def simulation_call():
    return lambda: mova.simulate("random-motion", duration_s=600.0, rate_hz=200.0)


def orientation_call():
    sim = mova.simulate("random-motion", duration_s=1200.0, rate_hz=200.0)  # EKF + RTS: ~0.4 s
    rec = types.SimpleNamespace(t_s=sim["t"], acc=sim["acc"], gyr=sim["gyr"], mag=sim["mag"])
    return lambda: mova.estimate_orientation(rec, smooth=True)


def streaming_batch_call():
    sim = mova.simulate("random-motion", duration_s=60.0, rate_hz=200.0)
    gyr, acc, mag = sim["gyr"], sim["acc"], sim["mag"]

    def call():
        # A filter per call (one filter refuses to be shared by two threads); 12 000 samples a
        # batch, small enough for the caches: 200 batches take ~0.4 s.
        ekf = mova.OrientationEkf()
        for _ in range(200):
            ekf.update_batch(gyr, acc, 0.005, mag=mag)
    return call


CASES = {"analyse_tremor": tremor_call, "calibrate_accelerometer": calibration_call,
         "simulate": simulation_call, "estimate_orientation": orientation_call,
         "OrientationEkf.update_batch": streaming_batch_call}


def wall_threads(call, count):
    """Wall time of `count` calls, each in a thread of its own, started together. One call is
    timed in a thread too: a new thread's allocations fault in fresh pages (glibc gives it an
    arena of its own), which the warmed-up main thread would not pay, so the two-thread time is
    compared with like."""
    barrier = threading.Barrier(count + 1)
    errors = []

    def work():
        barrier.wait()
        try:
            call()
        except Exception as error:  # noqa: BLE001 - reported below
            errors.append(error)

    threads = [threading.Thread(target=work) for _ in range(count)]
    for t in threads:
        t.start()
    barrier.wait()
    start = time.perf_counter()
    for t in threads:
        t.join()
    elapsed = time.perf_counter() - start
    assert not errors, errors
    return elapsed


@pytest.mark.parametrize("name", sorted(CASES))
def test_two_threads_overlap(name):
    call = CASES[name]()
    call()  # warm up (imports, first-touch allocations)
    ratios = []
    for _ in range(5):
        one = wall_threads(call, 1)
        two = wall_threads(call, 2)
        ratios.append(two / one)
        print(f"{name}: one {one:.3f} s, two {two:.3f} s")
        if two < 1.6 * one:
            break
    assert 0.1 < one < 5.0, f"one {name} call took {one:.3f} s; resize the case"
    assert min(ratios) < 1.6, (f"two {name} calls in two threads took {min(ratios):.2f} × one "
                               f"(best of {len(ratios)}): the GIL is not released")


def longest_stall_while(target):
    """The longest time a Python loop in this thread did not run while target() ran in
    another, and the time target() took."""
    worker = threading.Thread(target=target)
    start = last = time.perf_counter()
    worker.start()
    longest = 0.0
    while worker.is_alive():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    return longest, time.perf_counter() - start


@pytest.mark.parametrize("name", sorted(CASES))
def test_python_runs_during_the_call(name):
    call = CASES[name]()
    call()  # warm up
    tries = []
    for _ in range(3):
        tries.append(longest_stall_while(call))
        stall, wall = tries[-1]
        if stall < 0.25 * wall:
            break
    # Held for the call, the GIL would stop the loop for the whole C++ part (most of the call);
    # released, the loop stops only for the interpreter's switch interval (5 ms) and the
    # conversions of the arguments and of the result, or when other processes take the cores.
    assert stall < 0.25 * wall, (f"a Python loop stalled {stall:.3f} s of the {wall:.3f} s that "
                                 f"{name} ran in another thread: the call holds the GIL")

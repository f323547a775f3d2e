"""A comparison on a Ray cluster of two nodes survives the loss of a node; one that loses its
only node with a CPU stops with a one-line error instead of hanging, and one whose driver is
killed, finishes with --resume.  In every case its files are the same bytes as the comparison
run without Ray (every evaluation, every result).  Slow: three clusters, six comparisons."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest
from local_cluster import LocalCluster, command_line

pytestmark = pytest.mark.slow

# two methods x two seeds; 4 x 6 = 24 evaluations a run, 6 batches: long enough to cut
GRID = ["--terrains", "rock", "--algorithms", "pso,gwo", "--seeds", "2", "--particles", "4",
        "--iterations", "6", "--no-figures", "--quiet"]
RUNS, EVALUATIONS = 4, 4 * 24
CUT_AT = 12  # checkpointed evaluations before a kill: some work done, most of it not
RUN_S = 300.0  # a comparison taking longer than this hangs
TIMEOUT_S = 10  # the executor's wait for a cluster without a CPU (default 300 s)


def compare(out: Path, *options: str) -> list[str]:
    return [sys.executable, "-m", "tgpso.cli", "compare", *GRID, "--out", str(out), *options]


def on_cluster(cluster: LocalCluster, out: Path, *options: str) -> list[str]:
    return compare(out, "--executor", "ray", "--address", cluster.address, "--workers", "2",
                   *options)


def checkpointed(out: Path) -> int:
    """Evaluations the runs in ``out`` have checkpointed."""
    total = 0
    for path in out.glob("runs/*/*/seed*/checkpoint.json"):
        try:
            total += int(json.loads(path.read_text())["evaluations"])
        except (OSError, ValueError, KeyError):  # replaced while read: counted next time
            pass
    return total


def finished_runs(out: Path) -> int:
    return len(list(out.glob("runs/*/*/seed*/result.json")))


def files(root: Path) -> dict[str, bytes]:
    """Every file of a comparison but the wall-clock one."""
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file() and p.name != "timing.json"}


def start(cmd: list[str], log: Path, env: dict[str, str]) -> subprocess.Popen[bytes]:
    with log.open("ab") as out:
        return subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT)


def finish(proc: subprocess.Popen[bytes], log: Path) -> int:
    try:
        return proc.wait(timeout=RUN_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        pytest.fail(f"the comparison hung (> {RUN_S:g} s):\n{log.read_text()[-3000:]}")


def wait_for_checkpoints(out: Path, proc: subprocess.Popen[bytes], log: Path) -> None:
    deadline = time.monotonic() + RUN_S
    while checkpointed(out) < CUT_AT:
        if proc.poll() is not None or time.monotonic() > deadline:
            pytest.fail(f"no {CUT_AT} evaluations checkpointed:\n{log.read_text()[-3000:]}")
        time.sleep(0.05)


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> dict[str, bytes]:
    """The comparison without Ray: one local worker process."""
    out = tmp_path_factory.mktemp("reference") / "compare"
    subprocess.run(compare(out, "--executor", "local", "--workers", "1"), check=True,
                   timeout=RUN_S, capture_output=True)
    got = files(out)
    rows = [got[f"runs/rock/{a}/seed{s}/evaluations.csv"].count(b"\n") - 1
            for a in ("pso", "gwo") for s in (0, 1)]
    assert rows == [EVALUATIONS // RUNS] * RUNS  # every evaluation of the budget
    return got


def test_a_comparison_survives_the_loss_of_a_node(ray_cluster: LocalCluster,
                                                 reference: dict[str, bytes],
                                                 tmp_path: Path) -> None:
    ray_cluster.start_head()
    ray_cluster.start_node("node2")
    ray_cluster.wait_for_nodes(2)
    out, log = tmp_path / "compare", tmp_path / "driver.log"
    driver = start(on_cluster(ray_cluster, out), log, ray_cluster.env_for("driver"))
    wait_for_checkpoints(out, driver, log)
    workers = [p for p in ray_cluster.node_pids("node2") if command_line(p).startswith("ray::")]
    assert workers, "node 2 ran no Ray worker: the test would not lose any work"
    ray_cluster.kill_node("node2")
    assert finished_runs(out) < RUNS, "the comparison ended before the node was lost"
    assert finish(driver, log) == 0, log.read_text()[-3000:]  # on the head alone
    assert ray_cluster.alive_nodes() == 1
    assert files(out) == reference


def test_a_comparison_without_a_cpu_left_stops_and_resumes_when_a_node_joins(
        ray_cluster: LocalCluster, reference: dict[str, bytes], tmp_path: Path) -> None:
    ray_cluster.start_head(cpus=0)  # as on many clusters: the head schedules nothing
    ray_cluster.start_node("node2")
    ray_cluster.wait_for_nodes(2)
    out, log = tmp_path / "compare", tmp_path / "driver.log"
    env = {**ray_cluster.env_for("driver"), "TGPSO_RAY_TIMEOUT_S": str(TIMEOUT_S)}
    driver = start(on_cluster(ray_cluster, out), log, env)
    wait_for_checkpoints(out, driver, log)
    ray_cluster.kill_node("node2")
    lost = time.monotonic()
    assert finish(driver, log) == 1
    assert time.monotonic() - lost < TIMEOUT_S + 60  # Ray's notice that the node is dead
    errors = [line for line in log.read_text().splitlines() if line.startswith("tgpso:")]
    assert len(errors) == 1, log.read_text()[-3000:]  # one line, no traceback
    assert errors[0].startswith(f"tgpso: error: ray: {ray_cluster.address} has had no CPU "
                                f"for {TIMEOUT_S} s"), errors[0]
    assert "Traceback" not in log.read_text() and "rerun with --resume" in errors[0]
    assert 0 < checkpointed(out) and finished_runs(out) < RUNS
    ray_cluster.start_node("node3")
    again = start(on_cluster(ray_cluster, out, "--resume"), log, ray_cluster.env_for("driver2"))
    assert finish(again, log) == 0, log.read_text()[-3000:]
    assert files(out) == reference


def test_a_comparison_whose_driver_is_killed_finishes_with_resume(
        ray_cluster: LocalCluster, reference: dict[str, bytes], tmp_path: Path) -> None:
    ray_cluster.start_head()
    ray_cluster.start_node("node2")
    ray_cluster.wait_for_nodes(2)
    out, log = tmp_path / "compare", tmp_path / "driver.log"
    driver = start(on_cluster(ray_cluster, out), log, ray_cluster.env_for("driver"))
    wait_for_checkpoints(out, driver, log)
    driver.kill()
    driver.wait(timeout=30)
    assert 0 < checkpointed(out) and finished_runs(out) < RUNS
    assert files(out) != reference
    again = start(on_cluster(ray_cluster, out, "--resume"), log, ray_cluster.env_for("driver2"))
    assert finish(again, log) == 0, log.read_text()[-3000:]
    assert files(out) == reference

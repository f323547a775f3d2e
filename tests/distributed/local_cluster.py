"""A Ray cluster on this machine (a head and a second node, one CPU each), with
its own temporary folder and free ports so that it cannot meet another Ray instance here, and
a way to lose a node: every process of a node carries a marker in its environment (the node's
processes inherit it: the raylet, its Ray workers), so a node's processes are found and
killed by that marker, and nothing else is.  Linux (/proc) only."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
import uuid
from pathlib import Path

import tgpso

RAY_START_S = 60.0  # a node must come up within this
MARKER = "TGPSO_TEST_RAY_NODE"


def _free_ports(count: int) -> list[int]:
    """``count`` distinct ports free now on the loopback (kept bound until all are chosen)."""
    socks = []
    try:
        for _ in range(count):
            s = socket.socket()
            s.bind(("127.0.0.1", 0))
            socks.append(s)
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


def _worker_port_range() -> tuple[int, int]:
    """20 consecutive free ports (Ray's worker processes listen on them)."""
    for _ in range(200):
        base = 20000 + int.from_bytes(os.urandom(2), "little") % 30000
        ports = range(base, base + 20)
        try:
            socks = []
            for p in ports:
                s = socket.socket()
                socks.append(s)
                s.bind(("127.0.0.1", p))
            return base, base + 19
        except OSError:
            continue
        finally:
            for s in socks:
                s.close()
    raise RuntimeError("no range of 20 free ports")


def marked_pids(marker: str, prefix: bool = False) -> list[int]:
    """Processes whose environment holds ``MARKER=marker`` (or, with ``prefix``, a value
    starting with ``marker``); only our own processes are readable."""
    needle = f"{MARKER}={marker}".encode()
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            env = (entry / "environ").read_bytes().split(b"\0")
        except OSError:  # gone, or another user's
            continue
        if any(v == needle or (prefix and v.startswith(needle)) for v in env):
            pids.append(int(entry.name))
    return pids


def command_line(pid: int) -> str:
    try:
        return (Path("/proc") / str(pid) / "cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def kill_marked(marker: str, prefix: bool = False) -> list[int]:
    """SIGKILL every process of ``marker`` until none is left; the pids killed."""
    killed: list[int] = []
    for _ in range(50):
        pids = marked_pids(marker, prefix)
        if not pids:
            break
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            except ProcessLookupError:
                pass
        time.sleep(0.1)
    return killed


class LocalCluster:
    """``ray start --block`` processes: a head (one CPU, or none) and nodes of one CPU."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self.temp_dir = root / "ray"
        self.run_id = uuid.uuid4().hex[:12]
        self.nodes: dict[str, subprocess.Popen[bytes]] = {}
        # the workers import this very tgpso (a source checkout or an installed package)
        src = str(Path(tgpso.__file__).resolve().parent.parent)
        paths = [src, *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
        self.env = {**os.environ, "PYTHONPATH": os.pathsep.join(paths),
                    "RAY_USAGE_STATS_ENABLED": "0"}
        self.env.pop("RAY_ADDRESS", None)
        self.port = 0

    @property
    def address(self) -> str:
        return f"127.0.0.1:{self.port}"

    def marker(self, name: str) -> str:
        return f"{self.run_id}-{name}"

    def start_head(self, cpus: int = 1) -> None:
        (self.port, *ports) = _free_ports(8)
        low, high = _worker_port_range()
        self._start("head", [
            "--head", f"--num-cpus={cpus}", f"--port={self.port}",
            f"--node-manager-port={ports[0]}",
            f"--object-manager-port={ports[1]}", "--include-dashboard=false",
            f"--dashboard-port={ports[2]}", f"--dashboard-agent-listen-port={ports[3]}",
            f"--dashboard-agent-grpc-port={ports[4]}", f"--metrics-export-port={ports[5]}",
            f"--runtime-env-agent-port={ports[6]}", f"--min-worker-port={low}",
            f"--max-worker-port={high}", f"--temp-dir={self.temp_dir}",
            "--disable-usage-stats"])

    def start_node(self, name: str) -> None:
        """Join a node of one CPU."""
        ports = _free_ports(6)
        low, high = _worker_port_range()
        self._start(name, [
            f"--address={self.address}", "--num-cpus=1", f"--node-manager-port={ports[0]}",
            f"--object-manager-port={ports[1]}", f"--dashboard-agent-listen-port={ports[2]}",
            f"--dashboard-agent-grpc-port={ports[3]}", f"--metrics-export-port={ports[4]}",
            f"--runtime-env-agent-port={ports[5]}", f"--min-worker-port={low}",
            f"--max-worker-port={high}", f"--temp-dir={self.temp_dir}"])

    def _start(self, name: str, options: list[str]) -> None:
        ray = str(Path(sys.executable).with_name("ray"))
        log = self.root / f"{name}.log"
        env = self.env_for(name)
        with log.open("wb") as out:
            self.nodes[name] = subprocess.Popen(
                [ray, "start", "--block", "--node-ip-address=127.0.0.1",
                 *options], env=env, stdout=out, stderr=subprocess.STDOUT,
                start_new_session=True)
        deadline = time.monotonic() + RAY_START_S
        while b"Ray runtime started" not in log.read_bytes():
            if self.nodes[name].poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"ray start {name} failed:\n{log.read_text()[-2000:]}")
            time.sleep(0.2)

    def alive_nodes(self) -> int:
        """Nodes the cluster counts alive (asked from a fresh driver)."""
        code = (f"import ray; ray.init(address={self.address!r}, log_to_driver=False); "
                "print(sum(n['Alive'] for n in ray.nodes()))")
        out = subprocess.run([sys.executable, "-c", code], env=self.env, capture_output=True,
                             timeout=120, check=True)
        return int(out.stdout.split()[-1])

    def wait_for_nodes(self, count: int, timeout_s: float = RAY_START_S) -> None:
        deadline = time.monotonic() + timeout_s
        while (alive := self.alive_nodes()) != count:
            if time.monotonic() > deadline:
                raise RuntimeError(f"the cluster has {alive} nodes alive, not {count}")
            time.sleep(1.0)

    def kill_node(self, name: str) -> list[int]:
        """Lose node ``name``: SIGKILL all its processes (no clean shutdown)."""
        killed = kill_marked(self.marker(name))
        self.nodes[name].wait(timeout=30)
        return killed

    def node_pids(self, name: str) -> list[int]:
        return marked_pids(self.marker(name))

    def env_for(self, name: str) -> dict[str, str]:
        """The environment of a process of this test (a driver, say): stop() kills it."""
        return {**self.env, MARKER: self.marker(name)}

    def stop(self) -> None:
        """Kill every process this cluster's test started (nodes, drivers, their children)."""
        kill_marked(self.marker(""), prefix=True)
        for node in self.nodes.values():
            try:
                node.wait(timeout=30)
            except subprocess.TimeoutExpired:
                pass

#!/usr/bin/env python3
"""No process of a single-machine run listens on a non-loopback address (docs/sockets.md): the
listening TCP sockets of every process of a running MPMD and separate launch (mpirun, ompi-server,
coupler, participants) are read from /proc/<pid>/fd and /proc/net/tcp{,6}."""
import ipaddress
import os
import signal
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import ENV, Report, Runner, args, finish, run_pids, wait_for  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("runtime_sockets", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/oscillator.toml")
sets = ["run.end_time=1e5", "coupling.window=0.1", "output.progress_interval=1"]


def listening():
    """inode -> 'address:port' of every listening TCP socket (IPv4 and IPv6)."""
    found = {}
    for table, v6 in (("/proc/net/tcp", False), ("/proc/net/tcp6", True)):
        if not os.path.exists(table):
            continue
        with open(table) as f:
            next(f)
            for row in f:
                col = row.split()
                if col[3] != "0A":  # TCP_LISTEN
                    continue
                hexaddr, hexport = col[1].split(":")
                raw = bytes.fromhex(hexaddr)
                if v6:  # four little-endian 32-bit words
                    raw = b"".join(raw[i:i + 4][::-1] for i in range(0, 16, 4))
                    addr = ipaddress.IPv6Address(raw)
                else:
                    addr = ipaddress.IPv4Address(raw[::-1])
                found[col[9]] = (addr, int(hexport, 16))
    return found


def sockets_of(pid):
    inodes = set()
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                link = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if link.startswith("socket:["):
                inodes.add(link[8:-1])
    except OSError:
        pass
    return inodes


for launch in ("mpmd", "separate"):
    out = os.path.join(a.work, launch)
    proc = subprocess.Popen(r.command(scene, out, sets, launch), env=ENV, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    log = os.path.join(out, "run.log")
    started = wait_for(lambda: os.path.exists(log) and "[coupler] t =" in open(log).read(), 90)
    rep.check(f"{launch}_started", 1.0 if started else 0.0, 1.0, 0, "equal")
    pids = run_pids(out)
    table = listening()
    socks = [(pid, table[i]) for pid in pids for i in sockets_of(pid) if i in table]
    exes = {}
    for pid in pids:
        try:
            exes[pid] = os.path.basename(os.readlink(f"/proc/{pid}/exe"))
        except OSError:
            exes[pid] = "?"
    for pid, (addr, port) in socks:
        print(f"{launch}: {exes[pid]} (pid {pid}) listens on {addr}:{port}")
    public = [(exes[pid], str(addr), port) for pid, (addr, port) in socks if not addr.is_loopback]
    rep.check(f"{launch}_processes_found", len(pids), 3, 0, "at_least")
    # mpirun's out-of-band channel must listen somewhere: the test sees the run's sockets at all
    rep.check(f"{launch}_listeners_found", len(socks), 1, 0, "at_least")
    rep.check(f"{launch}_no_public_listener", len(public), 0, 0, "equal")
    if public:
        print(f"{launch}: listening beyond loopback: {public}")
    os.killpg(proc.pid, signal.SIGTERM)
    finish(proc, 30)
    rep.check(f"{launch}_stopped", proc.returncode, 143, 0, "equal")
rep.finish()

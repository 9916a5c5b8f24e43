#!/usr/bin/python3
"""A real single-node Slurm cluster on localhost, for the tests of Slurm arrays.

    /usr/bin/python3 tests/support/slurm_cluster.py start DIR
    /usr/bin/python3 tests/support/slurm_cluster.py stop DIR
    export SLURM_CONF=DIR/slurm.conf     # then sbatch, squeue, sinfo, scontrol, scancel reach it

`start` stops a cluster still running from DIR, empties DIR, makes a munge key, starts munged,
writes DIR/slurm.conf (this machine's node line from `slurmd -C`, free ports picked on
127.0.0.1, the user running it as SlurmUser and SlurmdUser), starts slurmctld and slurmd and waits
until `sinfo` shows the node idle. On failure it says why, prints the tails of the daemons' logs,
stops what it started and exits 1. `stop` cancels the cluster's jobs, then ends each daemon by the
PID recorded at its start (SIGTERM, then SIGKILL), waiting until it has exited.

The daemons run in the foreground of their own sessions with their output in files, so the
command that started them (a ctest fixture) returns while they run. PID 1 on these machines is not
systemd and reaps exited processes late: a process counts as running while /proc/PID/stat names
the daemon in a state other than Z (zombie) or X, and only a process whose environment holds this
DIR's SLURM_CONF is ever signalled (never another cluster's daemon, nor a reused PID).

DIR holds:
    slurm.conf                                   the cluster's configuration (SLURM_CONF)
    jobcomp.txt                                  one line per finished job or array task
    log/{slurmctld,slurmd}.log                   Slurm's log files
    log/{munged,slurmctld,slurmd}.out            each daemon's stderr: in the foreground the Slurm
                                                 daemons copy their log there (with what came before
                                                 it opened), and munged logs only there
    pid/{munged,slurmctld,slurmd}                the PIDs `stop` ends
    munge/ (key, socket, seed), state/ (StateSaveLocation), spool/ (SlurmdSpoolDir),
    run/ (the daemons' own pid files), plugstack.conf (empty: no SPANK plugins)
"""
import os
import pwd
import shutil
import signal
import socket
import subprocess
import sys
import time

MARKER = "# A single-node test cluster written by tests/support/slurm_cluster.py"
DAEMONS = ("munged", "slurmctld", "slurmd")
NEEDED = ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scontrol",
          "scancel")
START_TIMEOUT_S = 30.0
# What a node that will not become idle shows (e.g. INVAL: a RealMemory above what slurmd finds).
REFUSED_NODE_STATES = {"inval", "drain", "drained"}
STOP_TIMEOUT_S = 10.0
# Unix socket paths (munged's, slurmd's per-step sockets in the spool) hold at most 107 bytes.
MAX_DIR_LENGTH = 70


class ClusterError(Exception):
    pass


def running(pid, name, conf):
    """True while PID is the daemon NAME started for CONF (its SLURM_CONF) and has not exited (a
    zombie has exited)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            fields = stat.read()
        with open(f"/proc/{pid}/environ", "rb") as environ:
            ours = f"SLURM_CONF={conf}".encode() in environ.read().split(b"\0")
    except OSError:
        return False
    comm = fields[fields.index("(") + 1:fields.rindex(")")]
    state = fields[fields.rindex(")") + 2]
    return ours and comm == name[:15] and state not in "ZX"


def user_name():
    return pwd.getpwuid(os.getuid()).pw_name


def wait_until(predicate, timeout_s, period_s=0.05):
    deadline = time.monotonic() + timeout_s
    while True:
        if predicate():
            return True
        if time.monotonic() > deadline:
            return False
        time.sleep(period_s)


class Cluster:
    def __init__(self, directory):
        self.dir = os.path.abspath(directory)
        self.conf = os.path.join(self.dir, "slurm.conf")
        self.env = dict(os.environ, SLURM_CONF=self.conf)
        self.spawned = []  # the daemons this command started (whose logs tell why a start failed)

    def path(self, *parts):
        return os.path.join(self.dir, *parts)

    def running(self, name):
        pid = self.recorded_pid(name)
        return pid is not None and running(pid, name, self.conf)

    def recorded_pid(self, name):
        try:
            with open(self.path("pid", name)) as record:
                return int(record.read())
        except (OSError, ValueError):
            return None

    def log_tails(self, lines=25):
        tails = []
        for name in self.spawned:
            log = self.path("log", name + ".out")
            if os.path.exists(log) and os.path.getsize(log):
                with open(log, errors="replace") as text:
                    tail = text.read().splitlines()[-lines:]
                tails.append(f"--- {log} (last {len(tail)} lines)\n" + "\n".join(tail))
        return "\n".join(tails)

    # ----- start

    def check_machine(self):
        missing = [tool for tool in NEEDED if shutil.which(tool) is None]
        if missing:
            raise ClusterError(
                f"cannot run Slurm here: {', '.join(missing)} not found; install Debian's "
                "slurmctld slurmd slurm-client munge (scripts/install-deps --test, as `make test` "
                "does)")
        if len(self.dir) > MAX_DIR_LENGTH:
            raise ClusterError(
                f"{self.dir} is {len(self.dir)} characters long; the cluster's folder must have at "
                f"most {MAX_DIR_LENGTH} so its Unix sockets fit in 107 bytes (build in a shorter "
                "path)")

    def empty_dir(self):
        if os.path.isdir(self.dir) and os.listdir(self.dir):
            if not self.is_ours():
                raise ClusterError(f"{self.dir} is not empty and holds no slurm.conf written by "
                                   "this script: refusing to empty it")
            shutil.rmtree(self.dir)
        for sub in ("log", "pid", "munge", "munge/socket", "state", "spool", "run"):
            os.makedirs(self.path(sub), exist_ok=True)
        # munged warns that its socket is unreachable unless every folder above it is 0755; the
        # key itself is 0400.
        for sub in ("", "munge", "munge/socket"):
            os.chmod(self.path(sub), 0o755)

    def is_ours(self):
        try:
            with open(self.conf) as conf:
                return conf.readline().rstrip("\n") == MARKER
        except OSError:
            return False

    def spawn(self, name, command):
        with open(self.path("log", name + ".out"), "ab") as out:
            process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=out,
                                       stderr=subprocess.STDOUT, start_new_session=True,
                                       env=self.env, cwd=self.dir)
        with open(self.path("pid", name), "w") as record:
            record.write(f"{process.pid}\n")
        if name not in self.spawned:
            self.spawned.append(name)
        return process

    def start_munge(self):
        key = self.path("munge", "munge.key")
        subprocess.run(["mungekey", "--create", f"--keyfile={key}"], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        os.chmod(key, 0o400)
        munged = self.spawn("munged", [
            "munged", "--foreground", "--force", f"--socket={self.munge_socket()}",
            f"--key-file={key}", f"--pid-file={self.path('run', 'munged.pid')}",
            f"--seed-file={self.path('munge', 'munged.seed')}"])
        if not wait_until(lambda: os.path.exists(self.munge_socket()) or munged.poll() is not None,
                          START_TIMEOUT_S):
            raise ClusterError(f"munged made no socket in {START_TIMEOUT_S:.0f} s")
        if munged.poll() is not None:
            raise ClusterError(f"munged exited with status {munged.returncode}")

    def munge_socket(self):
        return self.path("munge", "socket", "munge.socket")

    def node_line(self):
        probe = subprocess.run(["slurmd", "-C"], capture_output=True, text=True, env=self.env)
        line = next((l for l in probe.stdout.splitlines() if l.startswith("NodeName=")), None)
        if probe.returncode != 0 or line is None:
            raise ClusterError(f"`slurmd -C` printed no node line (status {probe.returncode}): "
                               f"{probe.stderr.strip()}")
        fields = [f for f in line.split() if not f.startswith("UpTime=")]
        return fields[0].split("=", 1)[1], " ".join(fields)

    def write_conf(self, node_name, node_line, ctld_port, slurmd_port):
        user = user_name()
        text = f"""{MARKER}
# (SLURM_CONF={self.conf}); started and stopped by it, on 127.0.0.1 only.
ClusterName=graspscope-test
SlurmctldHost=localhost
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser={user}
SlurmdUser={user}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={self.munge_socket()},cred_expire=10
StateSaveLocation={self.path('state')}
SlurmdSpoolDir={self.path('spool')}
SlurmctldPidFile={self.path('run', 'slurmctld.pid')}
SlurmdPidFile={self.path('run', 'slurmd.pid')}
SlurmctldLogFile={self.path('log', 'slurmctld.log')}
SlurmdLogFile={self.path('log', 'slurmd.log')}
PlugStackConfig={self.path('plugstack.conf')}
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0,sched_interval=5
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MailProg=/bin/true
JobCompType=jobcomp/filetxt
JobCompLoc={self.path('jobcomp.txt')}
MinJobAge=600
KillWait=2
ReturnToService=2
MpiDefault=none
{node_line} NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes={node_name} Default=YES MaxTime=INFINITE State=UP
"""
        with open(self.path("plugstack.conf"), "w"):
            pass  # no SPANK plugins (not the machine's /etc/slurm/plugstack.conf)
        with open(self.conf, "w") as conf:
            conf.write(text)

    def node_state(self):
        try:
            answer = subprocess.run(["sinfo", "-h", "-N", "-o", "%T"], capture_output=True,
                                    text=True, env=self.env, timeout=5)
        except subprocess.TimeoutExpired:
            return None
        return answer.stdout.strip() if answer.returncode == 0 else None

    def start_slurm(self, node_name, ctld_port, deadline):
        # slurmd and sinfo each wait a second before retrying a controller not listening yet.
        daemons = {"slurmctld": self.spawn("slurmctld", ["slurmctld", "-D", "-i"])}
        exited = lambda: [n for n, p in daemons.items() if p.poll() is not None]
        left = lambda: max(0.0, deadline - time.monotonic())
        ctld_pid = daemons["slurmctld"].pid
        wait_until(lambda: listening(ctld_port, ctld_pid) or exited(), left(), 0.01)
        if not exited() and not listening(ctld_port, ctld_pid):
            raise ClusterError(f"slurmctld does not listen on 127.0.0.1:{ctld_port} after "
                               f"{START_TIMEOUT_S:.0f} s")
        state = None
        if not exited():
            daemons["slurmd"] = self.spawn("slurmd", ["slurmd", "-D", "-N", node_name])

            def settled():
                nonlocal state
                if exited():
                    return True
                state = self.node_state()
                return state == "idle" or state in REFUSED_NODE_STATES

            wait_until(settled, left(), 0.02)
        if exited():
            name = exited()[0]
            raise ClusterError(f"{name} exited with status {daemons[name].returncode}")
        if state in REFUSED_NODE_STATES:
            raise ClusterError(f"slurmctld refused the node: sinfo says {state} (the reason is in "
                               "slurmctld.out)")
        if state != "idle":
            raise ClusterError(f"the node is not idle after {START_TIMEOUT_S:.0f} s (sinfo says "
                               f"{state or 'nothing'})")

    def start(self):
        self.check_machine()
        self.stop()
        self.empty_dir()
        began = time.monotonic()
        deadline = began + START_TIMEOUT_S  # for the whole start, tries on new ports included
        self.start_munge()
        node_name, node_line = self.node_line()
        for attempt in range(3):
            ctld_port, slurmd_port = free_ports(2)
            self.write_conf(node_name, node_line, ctld_port, slurmd_port)
            try:
                self.start_slurm(node_name, ctld_port, deadline)
                return time.monotonic() - began
            except ClusterError:
                in_use = "Address already in use" in self.log_tails(lines=1000)
                if not in_use or attempt == 2:
                    raise
                self.stop_daemons(("slurmd", "slurmctld"))
                for name in ("slurmctld", "slurmd"):
                    for suffix in (".log", ".out"):
                        log = self.path("log", name + suffix)
                        if os.path.exists(log):
                            os.replace(log, log + ".port-taken")

    # ----- stop

    def cancel_jobs(self):
        """Cancels every job of the cluster and waits until none runs, so no job outlives slurmd."""
        if not self.running("slurmctld"):
            return
        subprocess.run(["scancel", "--full", "--user", user_name()], env=self.env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=10)
        active = lambda: subprocess.run(
            ["squeue", "-h", "-t", "running,completing,configuring", "-o", "%i"],
            capture_output=True, text=True, env=self.env, timeout=10).stdout.strip()
        if not wait_until(lambda: not active(), STOP_TIMEOUT_S, 0.1):
            print(f"slurm_cluster: jobs still running after {STOP_TIMEOUT_S:.0f} s: {active()}",
                  file=sys.stderr)

    def stop_daemons(self, names):
        stubborn = []
        for name in names:
            pid = self.recorded_pid(name)
            if pid is None:
                continue
            for sig, timeout_s in ((signal.SIGTERM, STOP_TIMEOUT_S), (signal.SIGKILL, 5.0)):
                if not self.running(name):
                    break
                try:
                    os.kill(pid, sig)
                except ProcessLookupError:
                    break
                wait_until(lambda: not self.running(name), timeout_s)
            if self.running(name):
                stubborn.append(f"{name} (PID {pid})")
            else:
                os.unlink(self.path("pid", name))
        if stubborn:
            raise ClusterError(f"{', '.join(stubborn)} still running after SIGKILL")

    def stop(self):
        """Stops the cluster; False when none was running from DIR."""
        if not any(self.running(name) for name in DAEMONS):
            return False
        self.cancel_jobs()
        self.stop_daemons(reversed(DAEMONS))
        return True


def free_ports(count):
    """COUNT distinct TCP ports free on 127.0.0.1 now (the kernel's pick, so two builds differ)."""
    probes = [socket.socket(socket.AF_INET, socket.SOCK_STREAM) for _ in range(count)]
    try:
        for probe in probes:
            probe.bind(("127.0.0.1", 0))
        return [probe.getsockname()[1] for probe in probes]
    finally:
        for probe in probes:
            probe.close()


def listening(port, pid):
    """True once process PID listens on 127.0.0.1:PORT (read from /proc: a probing connection would
    make slurmctld log an error, and another process listening there does not count)."""
    wanted = f"0100007F:{port:04X}"
    with open("/proc/net/tcp") as table:
        inodes = {fields[9] for fields in (line.split() for line in table.readlines()[1:])
                  if fields[1] == wanted and fields[3] == "0A"}
    try:
        fds = os.listdir(f"/proc/{pid}/fd")
    except OSError:
        return False
    for fd in fds:
        try:
            if os.readlink(f"/proc/{pid}/fd/{fd}") in {f"socket:[{i}]" for i in inodes}:
                return True
        except OSError:
            pass
    return False


def main(argv):
    if len(argv) != 3 or argv[1] not in ("start", "stop"):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    cluster = Cluster(argv[2])
    try:
        if argv[1] == "start":
            seconds = cluster.start()
            print(f"slurm_cluster: node idle {seconds:.2f} s after start; "
                  f"export SLURM_CONF={cluster.conf}")
        else:
            began = time.monotonic()
            if cluster.stop():
                print(f"slurm_cluster: stopped in {time.monotonic() - began:.2f} s ({cluster.dir})")
            else:
                print(f"slurm_cluster: no cluster was running from {cluster.dir}")
        return 0
    except (ClusterError, subprocess.SubprocessError, OSError) as error:
        print(f"slurm_cluster: {argv[1]} failed: {error}", file=sys.stderr)
        if os.getuid() != 0:
            print(f"slurm_cluster: running as {user_name()} (uid {os.getuid()}), not root",
                  file=sys.stderr)
        if argv[1] == "start":
            tails = cluster.log_tails()
            if tails:
                print(tails, file=sys.stderr)
            try:
                cluster.stop_daemons(reversed(DAEMONS))
            except ClusterError as stuck:
                print(f"slurm_cluster: {stuck}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))

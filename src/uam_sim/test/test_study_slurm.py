#!/usr/bin/env python3
"""uam_study --backend slurm on a single-node Slurm that this test starts on localhost (src/uam_sim/README.md
"Studies"):

    test_study_slurm.py UAM_HEADLESS [--gtest_output=xml:FILE]

As root, in a temporary folder: munged with its own key and socket, slurmctld and slurmd (SlurmUser=root, its
own slurm.conf, state / spool / log folders, ProctrackType=proctrack/linuxproc, TaskPlugin=task/none,
SelectType=select/cons_tres, NodeName=localhost with this machine's CPUs, free ports on 127.0.0.1). It runs an
8-task study (test_short, --no-trajopt, 2 x 2 grid x 2 seeds) with --backend slurm and the same study with
--backend local, and checks that the two results.csv are identical, that the array script holds every task,
and that a resumed submission holds only the unfinished ones. The daemons it started are stopped by their PIDs.

Needs root and the Debian packages slurm-wlm and munge (make test / make deps installs them); without them the
test fails saying so, unless UAM_STUDY_SLURM_OPTIONAL=1 (then it is skipped with that message).
"""
import csv
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest

PKG = 'uam_sim'
HERE = os.path.dirname(os.path.abspath(__file__))
STUDY = os.path.join(HERE, '..', 'scripts', 'uam_study')
BINARY = None
DAEMONS = ('munged', 'mungekey', 'slurmctld', 'slurmd', 'sbatch', 'squeue', 'sinfo')
STUDY_TEXT = """
name: slurm_test
base_scenario: test_short
grid:
  traffic.count: [1, 2]
  scheduler.window_k: [2, 3]
seeds: [3, 4]
metrics: [aircraft, landed, diverted, late, makespan_s, mean_delay_s, total_energy_kWh]
fixed:
  no_trajopt: true
"""


def missing_requirements():
    why = []
    if os.geteuid() != 0:
        why.append('not root (slurmd and SlurmUser=root need it)')
    for d in DAEMONS:
        if not shutil.which(d, path='/usr/sbin:/usr/bin:/sbin:/bin'):
            why.append('no %s (apt-get install slurm-wlm munge, or make deps)' % d)
    if BINARY is None or not os.access(BINARY, os.X_OK):
        why.append('no uam_headless binary given (test_study_slurm.py UAM_HEADLESS)')
    return why


def free_port():
    s = socket.socket()
    s.bind(('127.0.0.1', 0))
    port = s.getsockname()[1]
    s.close()
    return port


class LocalSlurm(object):
    """munged + slurmctld + slurmd in the foreground, all files under `root`; stop() ends exactly these PIDs."""

    def __init__(self, root):
        self.root = root
        self.procs = []
        self.env = dict(os.environ, SLURM_CONF=os.path.join(root, 'etc', 'slurm.conf'))
        for d in ('etc', 'munge', 'state', 'spool', 'log', 'run'):
            os.makedirs(os.path.join(root, d), mode=0o700, exist_ok=True)
        self.sock = os.path.join(root, 'munge', 'munge.socket')
        self.key = os.path.join(root, 'munge', 'munge.key')

    def log(self, name):
        return os.path.join(self.root, 'log', name)

    def start(self):
        subprocess.run(['mungekey', '--create', '--keyfile', self.key], check=True)
        os.chmod(self.key, 0o400)
        self.spawn('munged', ['munged', '--foreground', '--force', '--socket', self.sock, '--key-file', self.key,
                              '--log-file', self.log('munged.log'), '--pid-file', os.path.join(self.root, 'run', 'munged.pid'),
                              '--seed-file', os.path.join(self.root, 'munge', 'seed')])
        self.wait_for(lambda: os.path.exists(self.sock), 'munged socket', 'munged.log')
        cpus = os.cpu_count() or 1
        with open('/proc/meminfo') as f:
            mem_mb = int(next(l for l in f if l.startswith('MemTotal:')).split()[1]) // 1024 * 9 // 10
        conf = '\n'.join([
            'ClusterName=uamstudy',
            'SlurmctldHost=localhost(127.0.0.1)',
            'SlurmctldPort=%d' % free_port(),
            'SlurmdPort=%d' % free_port(),
            'SlurmUser=root',
            'SlurmdUser=root',
            'AuthType=auth/munge',
            'CredType=cred/munge',
            'AuthInfo=socket=%s' % self.sock,
            'StateSaveLocation=%s' % os.path.join(self.root, 'state'),
            'SlurmdSpoolDir=%s' % os.path.join(self.root, 'spool'),
            'SlurmctldPidFile=%s' % os.path.join(self.root, 'run', 'slurmctld.pid'),
            'SlurmdPidFile=%s' % os.path.join(self.root, 'run', 'slurmd.pid'),
            'SlurmctldLogFile=%s' % self.log('slurmctld.log'),
            'SlurmdLogFile=%s' % self.log('slurmd.log'),
            'ProctrackType=proctrack/linuxproc',
            'TaskPlugin=task/none',
            'SelectType=select/cons_tres',
            'SelectTypeParameters=CR_CPU',
            'SchedulerType=sched/backfill',
            'MpiDefault=none',
            'ReturnToService=2',
            'JobAcctGatherType=jobacct_gather/none',
            'AccountingStorageType=accounting_storage/none',
            'JobCompType=jobcomp/none',
            'SlurmctldDebug=info',
            'SlurmdDebug=info',
            'NodeName=localhost NodeAddr=127.0.0.1 CPUs=%d RealMemory=%d State=UNKNOWN' % (cpus, mem_mb),
            'PartitionName=study Nodes=localhost Default=YES MaxTime=INFINITE State=UP',
            ''])
        with open(self.env['SLURM_CONF'], 'w') as f:
            f.write(conf)
        # Slurm 22.05's slurmd loads a cgroup plugin whatever the proctrack and task plugins; without a cgroup.conf
        # it autodetects the version from /sys/fs/cgroup, which a chroot or container may not have mounted. The v1
        # plugin is named so that nothing is detected: with linuxproc and task/none nothing creates a cgroup.
        with open(os.path.join(os.path.dirname(self.env['SLURM_CONF']), 'cgroup.conf'), 'w') as f:
            f.write('CgroupPlugin=cgroup/v1\n')
        self.spawn('slurmctld', ['slurmctld', '-D', '-i', '-f', self.env['SLURM_CONF']])
        self.spawn('slurmd', ['slurmd', '-D', '-N', 'localhost', '-f', self.env['SLURM_CONF']])
        self.wait_for(self.node_idle, 'the node localhost idle in sinfo', 'slurmd.log', timeout=90)

    def spawn(self, name, cmd):
        out = open(self.log(name + '.stdout'), 'w')
        p = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, env=self.env)
        out.close()
        self.procs.append((name, p))

    def node_idle(self):
        for name, p in self.procs:
            if p.poll() is not None:
                raise RuntimeError('%s exited with %s: %s' % (name, p.returncode, self.tail(name)))
        r = subprocess.run(['sinfo', '-h', '-N', '-o', '%N %t'], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, env=self.env)
        return r.returncode == 0 and 'localhost idle' in r.stdout

    def tail(self, name):
        text = ''
        for path in (self.log(name + '.log'), self.log(name + '.stdout')):
            if os.path.exists(path):
                with open(path) as f:
                    text += ''.join(f.readlines()[-15:])
        return text

    def wait_for(self, cond, what, log, timeout=30):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if cond():
                return
            time.sleep(0.3)
        raise RuntimeError('timed out waiting for %s; %s:\n%s' % (what, log, self.tail(log.split('.')[0])))

    def stop(self):
        """Cancels what is left in the queue, stops the daemons by PID, then any slurmstepd they left (the
        processes whose environment names this cluster's slurm.conf)."""
        if any(name == 'slurmctld' and p.poll() is None for name, p in self.procs):
            q = subprocess.run(['squeue', '-h', '-o', '%A'], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                               universal_newlines=True, env=self.env)
            jobs = q.stdout.split()
            if jobs:
                subprocess.run(['scancel'] + jobs, env=self.env)
            deadline = time.time() + 30
            while jobs and time.time() < deadline:
                time.sleep(0.5)
                q = subprocess.run(['squeue', '-h', '-o', '%A'], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                   universal_newlines=True, env=self.env)
                jobs = q.stdout.split()
        for name, p in reversed(self.procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for name, p in reversed(self.procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self.procs = []
        for pid in self.leftover_pids():
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass

    def leftover_pids(self):
        mark = ('SLURM_CONF=' + self.env['SLURM_CONF']).encode()
        pids = []
        for entry in os.listdir('/proc'):
            if not entry.isdigit() or int(entry) == os.getpid():
                continue
            try:
                with open('/proc/%s/environ' % entry, 'rb') as f:
                    if mark in f.read().split(b'\0'):
                        pids.append(int(entry))
            except OSError:
                continue
        return pids


def read(path):
    with open(path) as f:
        return f.read()


class StudySlurm(unittest.TestCase):
    def setUp(self):
        why = missing_requirements()
        if why:
            message = 'the local Slurm cannot be started: ' + '; '.join(why)
            if os.environ.get('UAM_STUDY_SLURM_OPTIONAL') == '1':
                self.skipTest(message)
            self.fail(message + ' (set UAM_STUDY_SLURM_OPTIONAL=1 to skip)')
        self.tmp = tempfile.mkdtemp(prefix='uam_study_slurm_')
        os.chmod(self.tmp, 0o755)  # the job's processes and munged's directory checks
        self.slurm = LocalSlurm(os.path.join(self.tmp, 'slurm'))
        try:
            self.slurm.start()
        except Exception:
            self.slurm.stop()
            raise
        with open(os.path.join(self.tmp, 'study.yaml'), 'w') as f:
            f.write(STUDY_TEXT)

    def tearDown(self):
        if hasattr(self, 'slurm'):
            self.slurm.stop()
            shutil.rmtree(self.tmp, ignore_errors=True)

    def uam_study(self, *args):
        cmd = ['/usr/bin/python3', STUDY, os.path.join(self.tmp, 'study.yaml'), '--headless', BINARY] + list(args)
        return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                              env=self.slurm.env, timeout=900)

    def test_slurm_results_equal_local_results(self):
        s_out, l_out = os.path.join(self.tmp, 'slurm_out'), os.path.join(self.tmp, 'local_out')
        r = self.uam_study('--backend', 'slurm', '--out', s_out, '--partition', 'study', '--time-limit', '00:10:00',
                           '--mem-mb', '500')
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr + self.slurm.tail('slurmctld'))
        self.assertIn('submitted job array', r.stdout)
        script = read(os.path.join(s_out, 'slurm', 'study.sbatch'))
        for line in ('#SBATCH --array=0-7', '#SBATCH --partition=study', '#SBATCH --time=00:10:00',
                     '#SBATCH --mem=500', '--run-task "$SLURM_ARRAY_TASK_ID" %s' % s_out):
            self.assertIn(line, script)
        for i in range(8):  # each array task wrote its own Slurm log and result
            tdir = os.path.join(s_out, 'tasks', 't%04d' % i)
            self.assertTrue(os.path.exists(os.path.join(tdir, 'slurm.txt')), tdir)
            self.assertTrue(os.path.exists(os.path.join(tdir, 'result.json')), tdir)
        r = self.uam_study('--backend', 'local', '--out', l_out, '--jobs', '2')
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        slurm_csv, local_csv = read(os.path.join(s_out, 'results.csv')), read(os.path.join(l_out, 'results.csv'))
        self.assertEqual(slurm_csv, local_csv)
        rows = list(csv.DictReader(local_csv.splitlines()))
        self.assertEqual(len(rows), 8)
        self.assertEqual({r['status'] for r in rows}, {'ok'})
        self.assertEqual(read(os.path.join(s_out, 'summary.csv')), read(os.path.join(l_out, 'summary.csv')))

        # resumed: two results removed -> an array of exactly those two; --no-wait returns, --collect merges
        for tid in ('t0002', 't0005'):
            os.remove(os.path.join(s_out, 'tasks', tid, 'result.json'))
        r = self.uam_study('--backend', 'slurm', '--out', s_out, '--no-wait')
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn('#SBATCH --array=2,5\n', read(os.path.join(s_out, 'slurm', 'study.sbatch')))
        job = read(os.path.join(s_out, 'slurm', 'jobs.txt')).splitlines()[-1].split()[0]
        deadline = time.time() + 600
        while time.time() < deadline:
            q = subprocess.run(['squeue', '-h', '-j', job], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               universal_newlines=True, env=self.slurm.env)
            if not q.stdout.strip():
                break
            time.sleep(1.0)
        r = self.uam_study('--out', s_out, '--collect')
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(read(os.path.join(s_out, 'results.csv')), local_csv)


if __name__ == '__main__':
    if len(sys.argv) > 1 and not sys.argv[1].startswith('--'):
        BINARY = sys.argv.pop(1)
    import rosunit
    rosunit.unitrun(PKG, 'study_slurm', '__main__', sysargs=sys.argv)

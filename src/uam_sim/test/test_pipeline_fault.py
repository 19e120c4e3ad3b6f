#!/usr/bin/env python3
"""Fault tests of the whole pipeline, run by rostest with pipeline_fault_*.test.

~fault = scheduler: once at least one flying aircraft holds a frozen assignment, the scheduler is
SIGKILLed (pid from its XML-RPC getPid); roslaunch respawns it. Asserted: a second scheduler epoch
was seen and the sim re-announced its flying aircraft; every aircraft landed (none diverted); the
aircraft frozen at the kill kept their slots (final RTA within 1 s of the frozen one); 0 separation
violations (analyze_bag) and the emergent pair rule on the final assignments; the bag holds every
message the nodes report, per publisher instance (two /uam_scheduler instances on /uam/rta).

~fault = worker: two trajectory workers (no respawn); once the first trajectory arrives, a worker is
SIGKILLed: the one that planned the first trajectory. Asserted: every aircraft landed, 0 separation
violations, trajectories keep arriving after the kill, all planned by the surviving worker
(Trajectory4D.planner), bag counts match per publisher instance.

Private params: ~bag, ~fault (scheduler | worker), ~timeout_s (wall).
"""
import os
import signal
import sys
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pipeline_checks as checks  # noqa: E402


def node_pid(node):
    """The process id of a ROS node through its slave API (what `rosnode info` uses)."""
    uri = rosnode.get_api_uri(rosgraph.Master('/uam_fault_test'), node, skip_cache=True)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid('/uam_fault_test')
    if code != 1:
        raise RuntimeError('getPid of %s failed' % node)
    return pid


class PipelineFaultTest(unittest.TestCase):
    def setUp(self):
        self.listener = checks.PipelineListener()
        self.bag = rospy.get_param('~bag')
        self.fault = rospy.get_param('~fault')
        self.timeout_s = rospy.get_param('~timeout_s', 150.0)
        self.deadline = time.time() + self.timeout_s

    def wait_for(self, what, condition):
        while not condition():
            self.assertFalse(self.listener.summary is not None, 'the run ended before ' + what)
            self.assertLess(time.time(), self.deadline, 'timed out waiting for ' + what)
            time.sleep(0.05)

    def frozen_flying(self):
        """Aircraft whose newest assignment is frozen and that have not landed yet: id -> assignment."""
        landed = {m.aircraft_id for m in self.listener.landings}
        return {a: m for a, m in self.listener.final_assignments().items() if m.frozen and a not in landed}

    def test_fault(self):
        if self.fault == 'scheduler':
            self.run_scheduler_fault()
        elif self.fault == 'worker':
            self.run_worker_fault()
        else:
            self.fail('unknown ~fault %r' % self.fault)

    def common_checks(self, s):
        self.assertFalse(s['timed_out'], s)
        self.assertEqual(s['landed'], s['aircraft'], s)
        self.assertEqual(s['diverted'], 0, s['diverted_ids'])
        self.assertEqual(s['callback_errors'], 0, s)
        checks.stop_recorder(self, self.bag)
        final = self.listener.final_assignments()
        self.assertEqual(len(final), s['aircraft'])
        checks.check_pair_rule(self, final)
        counts = checks.bag_counts(self.bag)
        checks.check_bag_holds_sim_counts(self, s, counts)
        instances = checks.check_upstream_instances(self, s, self.bag)
        a = checks.check_no_violations(self, self.bag)
        # analyze_bag counts per publisher instance too: every count matches, the restarted node's included
        self.assertTrue(a['counts_match'], a['count_mismatches'])
        return final, instances

    def run_scheduler_fault(self):
        self.wait_for('a flying aircraft with a frozen assignment', lambda: self.frozen_flying())
        frozen = self.frozen_flying()
        first_epoch = self.listener.epochs[-1].epoch if self.listener.epochs else None
        pid = node_pid('/uam_scheduler')
        os.kill(pid, signal.SIGKILL)
        rospy.loginfo('SIGKILLed /uam_scheduler (pid %d) while %s held frozen slots', pid, sorted(frozen))
        self.wait_for('a new scheduler epoch', lambda: self.listener.epochs and
                      self.listener.epochs[-1].epoch != first_epoch)
        new_epoch = self.listener.epochs[-1].epoch  # (the end-of-run stop respawns it once more)
        s = self.listener.wait_summary(self, max(1.0, self.deadline - time.time()))
        self.assertGreaterEqual(s['scheduler_epochs_seen'], 2, s)
        self.assertGreaterEqual(s['reannouncements'], 1, s)
        self.assertGreaterEqual(s['reannounced'], len(frozen), s)
        final, instances = self.common_checks(s)
        self.assertEqual(instances['/uam/rta'], {'/uam_scheduler': 2})  # the killed instance and its successor
        self.assertTrue(s['end_of_run']['all_stopped'], s['end_of_run'])
        self.assertEqual(sorted(s['end_of_run']['stopped_nodes']), ['/uam_scheduler', '/uam_trajopt'])
        for a, held in frozen.items():
            self.assertEqual(final[a].scheduler_epoch, new_epoch, '%s: no assignment from the new scheduler' % a)
            self.assertLessEqual(abs(final[a].rta.to_sec() - held.rta.to_sec()), checks.TOL_S,
                                 '%s: frozen slot %.1f moved to %.1f by the restart' %
                                 (a, held.rta.to_sec(), final[a].rta.to_sec()))
            self.assertEqual(final[a].pad, held.pad, a)

    def run_worker_fault(self):
        self.wait_for('a first trajectory', lambda: self.listener.traj)
        workers = {n for n in rosnode.get_node_names() if n.startswith('/uam_trajopt')}
        self.assertEqual(len(workers), 2, workers)
        kill = self.listener.traj[0].planner  # the worker that has planned: its aircraft must move
        self.assertIn(kill, workers)
        survivors = workers - {kill}
        pid = node_pid(kill)
        os.kill(pid, signal.SIGKILL)
        killed_at = time.time()
        rospy.loginfo('SIGKILLed %s (pid %d) after %d trajectories', kill, pid, len(self.listener.traj))
        s = self.listener.wait_summary(self, max(1.0, self.deadline - time.time()))
        self.common_checks(s)
        # the end-of-run stop (uam_trajopt*) reaches the surviving worker, not the dead one
        self.assertTrue(s['end_of_run']['all_stopped'], s['end_of_run'])
        self.assertEqual(sorted(s['end_of_run']['stopped_nodes']), sorted(['/uam_scheduler'] + list(survivors)))
        # 0.5 s wall for a message already on the wire when the worker died
        after = [m for m, t in zip(self.listener.traj, self.listener.traj_wall) if t > killed_at + 0.5]
        self.assertTrue(after, 'no trajectory after the kill')
        self.assertEqual({m.planner for m in after}, survivors)
        self.assertGreater(s['landed_on_optimized_trajectory'], 0, s)


if __name__ == '__main__':
    rospy.init_node('uam_fault_test')
    rostest.rosrun('uam_sim', 'pipeline_fault', PipelineFaultTest, sys.argv)

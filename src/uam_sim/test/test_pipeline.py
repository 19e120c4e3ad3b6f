#!/usr/bin/env python3
"""Integration test of the whole pipeline, run by rostest with pipeline_*.test.

Listens to every /uam topic while uam_sim runs a short seeded scenario with the scheduler (and
the trajectory optimizer when launched), waits for the sim's summary, stops the bag recorder,
then checks:
  - every ETA request got an RTA; the run ended with every aircraft landed or diverted;
  - the scheduled RTAs respect the emergent separation rule between every pair (leader i before
    trailer j: RTA_j >= landing_i, the leader's landing) and the actual landings respect
    it per pad (landing_j - landing_i >= t_v(j) - 1 s);
  - every Trajectory4D ends (reaches the meter fix) within 1 s of its RTA, and every aircraft
    landed within 1 s of the end of the plan it flew;
  - the bag holds every message the nodes report (sim counts, and this listener's own counts); the
    scheduler and the optimizer were stopped by the sim's end-of-run handshake before it counted, and
    per publisher of /uam/rta and /uam/trajectories the node's own count (header.seq + 1), what the sim
    received and what the bag holds agree (analyze_bag also checks the bag has every seq 0..n-1 once);
  - analyze_bag on the bag finds zero separation violations, and agrees with the sim on the battery counts
    (pipeline_checks.check_battery);
  - expect_late: the impossible demand reports LATE aircraft and still ends;
  - headless_scenario: uam_headless on the same scenario lands, diverts and reports LATE the same aircraft counts,
    with no separation violation, its last landing within one landing slot of the ROS run's.
Private params: ~bag (path the recorder writes), ~with_scheduler (false: the sim-only checks),
~traffic_file (the replayed traffic CSV, compared with the one analyze_bag writes), ~timeout_s (wall), ~expect_late (bool),
~expect_trajectories (bool: at least one optimized trajectory must be flown), ~with_trajopt (bool: the optimizer
runs, so the sim must have stopped it at the end), ~emergent (bool: check the
emergent pair rule on RTAs), ~headless_scenario (a scenario name: uam_headless runs it too and must agree,
check_headless_agrees).
"""
import os
import sys
import unittest

import rospy
import rostest
from uam_msgs.msg import EtaRequest, RtaAssignment, VehicleState

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pipeline_checks as checks  # noqa: E402
from pipeline_checks import TOL_S, load_analysis  # noqa: E402


class PipelineTest(unittest.TestCase):
    def setUp(self):
        self.listener = checks.PipelineListener()
        self.eta, self.rta, self.traj = self.listener.eta, self.listener.rta, self.listener.traj
        self.landings = self.listener.landings
        self.summary = None
        self.bag = rospy.get_param('~bag')
        self.timeout_s = rospy.get_param('~timeout_s', 120.0)
        self.expect_late = rospy.get_param('~expect_late', False)
        self.expect_trajectories = rospy.get_param('~expect_trajectories', False)
        self.with_trajopt = rospy.get_param('~with_trajopt', False)
        self.emergent = rospy.get_param('~emergent', True)
        self.with_scheduler = rospy.get_param('~with_scheduler', True)
        self.headless_scenario = rospy.get_param('~headless_scenario', '')

    def wait_summary(self):
        self.summary = self.listener.wait_summary(self, self.timeout_s)

    def stop_recorder(self):
        checks.stop_recorder(self, self.bag)

    def final_assignments(self):
        return self.listener.final_assignments()

    def test_pipeline(self):
        self.wait_summary()
        s = self.summary
        self.assertFalse(s['timed_out'], s)
        self.assertEqual(s['not_finished'], 0, s)
        self.assertEqual(s['landed'] + s['diverted'], s['aircraft'], s)
        self.stop_recorder()
        if not self.with_scheduler:
            self.check_without_scheduler()
            return

        # every ETA request answered
        requested = {m.aircraft_id for m in self.eta if m.action == EtaRequest.ACTION_UPDATE}
        final = self.final_assignments()
        answered = {a for a, m in final.items()
                    if m.status in (RtaAssignment.STATUS_SCHEDULED, RtaAssignment.STATUS_LATE)}
        self.assertEqual(requested, answered, 'aircraft without an RTA: %s' % sorted(requested - answered))
        self.assertEqual(len(requested), s['aircraft'])

        # separation of the scheduled RTAs: every pair, emergent rule (leader's landing before trailer's MF1)
        if self.emergent:
            checks.check_pair_rule(self, final)
        # actual landings per pad: the trailer lands at least its own descent time after the leader
        landed = {m.aircraft_id: m.header.stamp.to_sec() for m in self.landings
                  if m.phase == VehicleState.PHASE_LANDED}
        by_pad = {}
        for a, t in landed.items():
            by_pad.setdefault(final[a].pad, []).append((t, a))
        for pad, lst in by_pad.items():
            lst.sort()
            for (t_lead, lead), (t_trail, trail) in zip(lst, lst[1:]):
                need = final[trail].landing_time.to_sec() - final[trail].rta.to_sec()
                self.assertGreaterEqual(t_trail - t_lead, need - TOL_S, 'pad %d: %s after %s' % (pad, trail, lead))

        # trajectories reach the meter fix at their RTA; landings happen at the end of the flown plan
        last_traj = {}
        for m in self.traj:
            self.assertTrue(m.points, 'empty trajectory for %s' % m.aircraft_id)
            end = (m.header.stamp + m.points[-1].time_from_start).to_sec()
            self.assertLessEqual(abs(end - m.rta.to_sec()), TOL_S,
                                 '%s: trajectory ends %.2f s from its RTA' % (m.aircraft_id, end - m.rta.to_sec()))
            last_traj[m.aircraft_id] = end
        for a, t in landed.items():
            plan_end = last_traj.get(a)
            if plan_end is not None and abs(plan_end - t) < 1e-3:
                continue  # flew its optimized trajectory to the end
            sched_landing = final[a].landing_time.to_sec()
            if final[a].status == RtaAssignment.STATUS_SCHEDULED:
                self.assertLessEqual(abs(t - sched_landing), TOL_S,
                                     '%s (fallback) landed %.2f s off its scheduled landing' % (a, t - sched_landing))
        for a in s['optimized_ids']:  # the sim says it flew the trajectory: it ends at the landing
            self.assertIn(a, last_traj, a)
            self.assertLessEqual(abs(last_traj[a] - landed[a]), TOL_S, '%s: optimized landing off its trajectory' % a)
        self.assertEqual(len(s['optimized_ids']), s['landed_on_optimized_trajectory'])
        if self.expect_trajectories:
            self.assertGreater(s['landed_on_optimized_trajectory'], 0, s)

        # the bag holds every published message
        counts = checks.bag_counts(self.bag)
        checks.check_bag_holds_sim_counts(self, s, counts)
        # end-of-run handshake: the upstream nodes were stopped before the sim counted
        end = s['end_of_run']
        self.assertTrue(end['all_stopped'], end)
        expected_stopped = ['/uam_scheduler'] + (['/uam_trajopt'] if self.with_trajopt else [])
        self.assertEqual(sorted(end['stopped_nodes']), sorted(expected_stopped), end)
        self.assertEqual(sorted(s['upstream'].get('/uam/rta', {})), ['/uam_scheduler'], s['upstream'])
        for topic, by_node in s['upstream'].items():
            for node, c in by_node.items():
                self.assertEqual(c['received'], c['published'], '%s from %s: the sim missed messages' % (topic, node))
            self.assertEqual(sum(c['received'] for c in by_node.values()), s['received'][topic], topic)
        instances = checks.check_upstream_instances(self, s, self.bag)
        self.assertEqual(instances.get('/uam/rta', {}), {'/uam_scheduler': 1})  # no restart here
        self.assertEqual(counts.get('/uam/eta_requests', 0), len(self.eta))
        self.assertEqual(counts.get('/uam/rta', 0), len(self.rta))
        self.assertEqual(counts.get('/uam/trajectories', 0), len(self.traj))
        self.assertEqual(counts.get('/uam/landings', 0), len(self.landings))

        # the analysis of the bag
        analysis = load_analysis()
        a, _ = analysis.analyze(self.bag, plots=True)
        self.assertEqual(a['separation_violations'], 0, a['separation_violation_list'])
        self.assertTrue(a['counts_match'], a['count_mismatches'])
        self.assertEqual(a['landed'], s['landed'])
        self.assertEqual(a['landed_on_optimized_trajectory'], s['landed_on_optimized_trajectory'])
        self.assertEqual(sorted(a['late_ids']), sorted(s['late_ids']))
        checks.check_battery(self, s, a, self.landings)
        checks.check_battery_telemetry(self, s, a, self.bag)
        if self.expect_late:
            self.assertGreater(s['late'], 0, 'impossible demand but no LATE aircraft: %s' % s)
        else:
            self.assertEqual(s['diverted'], 0, s)
        if self.headless_scenario:
            self.check_headless_agrees(a)

    def check_headless_agrees(self, ros):
        """uam_headless on the same scenario: the same aircraft land, divert and are LATE, with no separation
        violation either way, and the last landing within one landing slot (the shortest emergent separation,
        151 s) of the ROS run's: the ROS pipeline answers each request one scheduler batch later and flies each
        trajectory 1-5 s wall after its RTA, the headless run does both at once (src/uam_sim/README.md
        "Headless runs"), so the sequence is the same and the times move by less than a slot."""
        import json
        import subprocess
        import tempfile
        with tempfile.TemporaryDirectory(prefix='uam_pipeline_headless_') as out:
            run = subprocess.run(['rosrun', 'uam_sim', 'uam_headless', '--scenario', self.headless_scenario,
                                  '--out', out, '--name', 'headless'],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                                 timeout=300)
            self.assertEqual(run.returncode, 0, run.stderr[-2000:])
            h = json.loads(run.stdout.strip().splitlines()[-1])
        for key in ('aircraft', 'landed', 'diverted', 'late', 'separation_violations'):
            self.assertEqual(h[key], ros[key], '%s: headless %s, ROS pipeline %s' % (key, h[key], ros[key]))
        self.assertLessEqual(abs(h['makespan_s'] - ros['makespan_s']), 151.0, (h['makespan_s'], ros['makespan_s']))

    def check_without_scheduler(self):
        """Sim alone: nobody answers, so every aircraft holds at MF1 and diverts after the timeout."""
        s = self.summary
        self.assertEqual(s['diverted'], s['aircraft'], s)
        self.assertEqual(len(self.rta), 0)
        self.assertEqual(s['end_of_run']['stopped_nodes'], [], s['end_of_run'])
        withdrawals = {m.aircraft_id for m in self.eta if m.action == EtaRequest.ACTION_WITHDRAW}
        self.assertEqual(len(withdrawals), s['aircraft'])
        counts = checks.bag_counts(self.bag)
        for topic in ('/uam/eta_requests', '/uam/vehicle_states', '/uam/landings', '/uam/markers'):
            self.assertEqual(counts.get(topic, 0), s['published'][topic], topic)
        self.assertEqual(counts.get('/uam/eta_requests', 0), len(self.eta))
        self.assertGreater(counts.get('/tf', 0), 0)
        self.assertEqual(counts.get('/tf_static', 0), 1)
        analysis = load_analysis()
        a, files = analysis.analyze(self.bag, plots=True)
        self.assertTrue(a['counts_match'], a['count_mismatches'])
        self.assertEqual(a['diverted'], s['aircraft'])
        checks.check_battery(self, s, a, self.landings)
        self.assertTrue(any(f.endswith('_soc_trace.csv') for f in files), files)
        self.assertTrue(any(f.endswith('_soc.png') for f in files), files)
        for f in files:
            self.assertTrue(os.path.getsize(f) > 0, f)
        replayed = rospy.get_param('~traffic_file', '')
        if replayed:
            self.check_replay(replayed, [f for f in files if f.endswith('_traffic.csv')][0])

    def check_replay(self, original, written):
        """The traffic the analysis writes from the bag is the traffic that was replayed."""
        import csv
        load = lambda p: {r['id']: r for r in csv.DictReader(open(p))}
        a, b = load(original), load(written)
        self.assertEqual(sorted(a), sorted(b))
        for i in a:
            self.assertEqual(a[i]['class'], b[i]['class'])
            self.assertEqual(a[i]['vehicle_type'], b[i]['vehicle_type'])
            bearing_diff = (float(a[i]['bearing_deg']) - float(b[i]['bearing_deg']) + 180.0) % 360.0 - 180.0
            self.assertAlmostEqual(bearing_diff, 0.0, delta=1e-9, msg='%s bearing (mod 360)' % i)
            for col, tol in (('entry_time_s', 1e-6), ('distance_m', 1e-6), ('altitude_m', 1e-9)):
                self.assertAlmostEqual(float(a[i][col]), float(b[i][col]), delta=tol, msg='%s %s' % (i, col))
            soc = a[i]['initial_soc']
            if soc:
                self.assertAlmostEqual(float(soc), float(b[i]['initial_soc']), delta=1e-12)


if __name__ == '__main__':
    rospy.init_node('uam_pipeline_test')
    rostest.rosrun('uam_sim', 'pipeline', PipelineTest, sys.argv)

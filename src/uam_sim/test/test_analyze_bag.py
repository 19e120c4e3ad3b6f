#!/usr/bin/env python3
"""analyze_bag's answers to files it cannot analyse, run by rostest with analyze_bag_errors.test.

Each case runs the script as a user would and asserts exit code 2, nothing on stdout and exactly one
line on stderr that names the file (and, for an unindexed bag, the `rosbag reindex FILE` command).
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rosbag
import rostest
from std_msgs.msg import String

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'scripts', 'analyze_bag')


def run(path):
    p = subprocess.run([sys.executable, SCRIPT, path, '--no-plots'], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=60)
    return p.returncode, p.stdout.decode('utf-8', 'replace'), p.stderr.decode('utf-8', 'replace')


class AnalyzeBagErrors(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='analyze_bag_test_')

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def assert_one_line_error(self, path, *needles):
        code, out, err = run(path)
        self.assertEqual(code, 2, err)
        self.assertEqual(out, '')
        self.assertEqual(err.count('\n'), 1, err)
        self.assertTrue(err.startswith('analyze_bag: error: '), err)
        self.assertNotIn('Traceback', err)
        for needle in (path,) + needles:
            self.assertIn(needle, err)

    def test_non_utf8_file_is_not_a_bag(self):
        path = os.path.join(self.dir, 'binary.bag')
        with open(path, 'wb') as f:
            f.write(b'\xff\xfe\x00\x80 not a bag \xc3\x28')
        self.assert_one_line_error(path, 'is not a ROS bag')

    def test_text_file_is_not_a_bag(self):
        path = os.path.join(self.dir, 'notes.bag')
        with open(path, 'w') as f:
            f.write('id,class\n')
        self.assert_one_line_error(path, 'is not a ROS bag')

    def test_directory_and_missing_file(self):
        self.assert_one_line_error(self.dir, 'is a directory')
        self.assert_one_line_error(os.path.join(self.dir, 'missing.bag'), 'no such bag')

    def test_unindexed_bag_says_to_reindex(self):
        # A copy taken while the recorder still has the bag open has no index, like a killed rosbag record.
        open_path = os.path.join(self.dir, 'recording.bag')
        path = os.path.join(self.dir, 'unindexed.bag')
        bag = rosbag.Bag(open_path, 'w')
        bag.write('/uam/sim_summary', String(data='{}'))
        bag.flush()
        shutil.copy(open_path, path)
        bag.close()
        self.assert_one_line_error(path, 'not indexed', 'run `rosbag reindex %s`' % path)


if __name__ == '__main__':
    rostest.rosrun('uam_sim', 'analyze_bag_errors', AnalyzeBagErrors, sys.argv)

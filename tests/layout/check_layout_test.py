#!/usr/bin/env python3
"""check_layout.py on small trees of its own: a clean one passes, and each kind of forbidden
dependency (an include across rooms, an outside library in the wrong room, a link between
targets of rooms, a shared file name spelled outside its owner) fails naming the file and line or
the target."""
import os
import subprocess
import sys
import tempfile
import unittest

CHECKER = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'check_layout.py')


class CheckLayoutTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.root = self.dir.name
        self.write('idl/config.proto', 'syntax = "proto2";\n')
        self.write('common/util/status.h', '#pragma once\n')
        self.write('common/dds/dds.h', '#include <dds/dds.h>\n#include "common/util/status.h"\n')
        self.write('actor/env/world.cc', '#include "common/util/status.h"\n#include "config.pb.h"\n'
                   '#include <btBulletDynamicsCommon.h>\n')
        self.write('learner/learner.cc', '#include "common/dds/dds.h"\n')
        # (target, CMake folder, sources, links)
        self.targets = [('cfsnav_util', 'common', 'util/status.cc', ''),
                        ('cfsnav_dds', 'common', 'dds/dds.cc', 'cfsnav_util;CycloneDDS::ddsc'),
                        ('cfsnav_env', 'actor/env', 'world.cc', 'cfsnav_util;/usr/lib/libBulletDynamics.so'),
                        ('cfsnav_learner', 'learner', 'learner.cc', 'cfsnav_dds')]

    def tearDown(self):
        self.dir.cleanup()

    def write(self, path, text):
        full = os.path.join(self.root, path)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, 'w') as f:
            f.write(text)

    def run_checker(self):
        tsv = os.path.join(self.root, 'targets.tsv')
        with open(tsv, 'w') as f:
            for name, folder, sources, links in self.targets:
                f.write(f'{name}\t{os.path.join(self.root, folder)}\t{sources}\t{links}\n')
        return subprocess.run([sys.executable, CHECKER, '--root', self.root, '--targets', tsv],
                              capture_output=True, text=True)

    def test_a_clean_tree_passes(self):
        result = self.run_checker()
        self.assertEqual(result.returncode, 0, result.stdout)

    def test_the_actor_side_including_the_learner_fails(self):
        self.write('actor/eval/policy.cc', '#include "common/util/status.h"\n#include "learner/learner.cc"\n')
        result = self.run_checker()
        self.assertEqual(result.returncode, 1)
        self.assertIn('actor/eval/policy.cc:2: actor/eval/ includes "learner/learner.cc"', result.stdout)

    def test_the_simulator_including_dds_fails(self):
        self.write('actor/env/swarm.h', '#include "common/dds/dds.h"\n')
        result = self.run_checker()
        self.assertEqual(result.returncode, 1)
        self.assertIn('actor/env/swarm.h:1: actor/env/ includes "common/dds/dds.h"', result.stdout)

    def test_common_including_what_stands_above_it_fails(self):
        self.write('common/util/bad.h', '#include "actor/env/world.cc"\n')
        self.assertIn('common/util/bad.h:1: common/util/ includes', self.run_checker().stdout)

    def test_an_outside_library_in_the_wrong_room_fails(self):
        self.write('learner/net.cc', '#include <dds/dds.h>\n')
        result = self.run_checker()
        self.assertEqual(result.returncode, 1)
        self.assertIn('learner/net.cc:1: includes <dds/dds.h>: only common/dds may include Cyclone DDS', result.stdout)

    def test_an_include_of_no_file_fails(self):
        self.write('learner/x.cc', '#include "learner/missing.h"\n')
        self.assertIn('which is no file of the tree', self.run_checker().stdout)

    def test_a_forbidden_link_between_targets_fails(self):
        self.targets.append(('cfsnav_eval', 'actor/eval', 'evaluate.cc', 'cfsnav_env;cfsnav_learner'))
        self.targets.append(('cfsnav_view', 'actor/env', 'view.cc', 'CycloneDDS::ddsc'))
        self.targets.append(('cfsnav_metrics', 'common', 'metrics/registry.cc', 'cfsnav_dds'))
        result = self.run_checker()
        self.assertEqual(result.returncode, 1)
        self.assertIn('target cfsnav_eval (actor/eval/) links cfsnav_learner (learner/)', result.stdout)
        self.assertIn('target cfsnav_view (actor/env/) links CycloneDDS::ddsc: only cfsnav_dds may link', result.stdout)
        self.assertIn('target cfsnav_metrics (common/metrics/) links cfsnav_dds (common/dds/)', result.stdout)
        self.assertNotIn('links cfsnav_env ', result.stdout)

    def test_a_shared_file_name_spelled_outside_its_owner_fails(self):
        self.write('common/metrics/run_layout.cc', 'std::string p = "metrics.jsonl";\n')
        self.write('deploy/launch.cc', '// reads <run_dir>/metrics.jsonl\nauto help = "tails metrics.jsonl";\n'
                   'auto p = run_dir + "/metrics.jsonl";\nauto q = fs::path(d) / "study.json";\n')
        self.write('tests/unit/deploy/launch_test.cc', 'auto p = run / "metrics.jsonl";\n')
        result = self.run_checker()
        self.assertEqual(result.returncode, 1)
        self.assertIn('deploy/launch.cc:3: spells "metrics.jsonl": only common/metrics/run_layout.cc may', result.stdout)
        self.assertIn('deploy/launch.cc:4: spells "study.json": only actor/eval/study.cc may', result.stdout)
        self.assertNotIn('launch.cc:1', result.stdout)  # a comment
        self.assertNotIn('launch.cc:2', result.stdout)  # prose, not a path
        self.assertNotIn('run_layout.cc', result.stdout.replace('only common/metrics/run_layout.cc', ''))
        self.assertNotIn('launch_test.cc', result.stdout)

    def test_bad_arguments_exit_2(self):
        result = subprocess.run([sys.executable, CHECKER, '--root', self.root, '--targets', '/nonexistent.tsv'],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn('--targets /nonexistent.tsv: no such file', result.stderr)


if __name__ == '__main__':
    unittest.main()

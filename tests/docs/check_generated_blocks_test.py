#!/usr/bin/env python3
"""check_generated_blocks.py on a small tree of its own: a block that is its file's text passes,
a stale one, a missing source, a missing heading and a block without an end fail naming the
line, and --fix rewrites a stale block (a whole file, or one section)."""
import os
import subprocess
import sys
import tempfile
import unittest

CHECKER = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'check_generated_blocks.py')


class CheckGeneratedBlocksTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.root = self.dir.name
        self.write('data/answers.md', '| a | b |\n|---|---|\n| 1 | 2 |\n')
        self.write('data/study.md', '# Study\n\n## Seeds\n\nfive\n\n## Time\n\n90 % at 4000\n')

    def tearDown(self):
        self.dir.cleanup()

    def write(self, path, text):
        full = os.path.join(self.root, path)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, 'w') as f:
            f.write(text)

    def read(self, path):
        with open(os.path.join(self.root, path)) as f:
            return f.read()

    def run_checker(self, *extra):
        return subprocess.run([sys.executable, CHECKER, '--root', self.root, *extra, 'page.md'],
                              capture_output=True, text=True)

    def test_blocks_that_are_their_text_pass(self):
        self.write('page.md', '# Page\n<!-- generated from data/answers.md -->\n| a | b |\n|---|---|\n| 1 | 2 |\n'
                   '<!-- end of generated block -->\n<!-- generated from data/study.md#Time -->\n90 % at 4000\n'
                   '<!-- end of generated block -->\n')
        result = self.run_checker()
        self.assertEqual(result.returncode, 0, result.stdout)

    def test_a_stale_block_fails_and_fix_rewrites_it(self):
        self.write('page.md', 'intro\n<!-- generated from data/study.md#Seeds -->\nfour\n'
                   '<!-- end of generated block -->\nafter\n')
        result = self.run_checker()
        self.assertEqual(result.returncode, 1)
        self.assertIn('page.md:2: the block from data/study.md#Seeds is not its text', result.stdout)
        self.assertEqual(self.run_checker('--fix').returncode, 0)
        self.assertEqual(self.read('page.md'),
                         'intro\n<!-- generated from data/study.md#Seeds -->\nfive\n<!-- end of generated block -->\nafter\n')
        self.assertEqual(self.run_checker().returncode, 0)

    def test_broken_blocks_fail_naming_the_line(self):
        self.write('page.md', '<!-- generated from data/none.md -->\nx\n<!-- end of generated block -->\n'
                   '<!-- generated from data/study.md#Nothing -->\n<!-- end of generated block -->\n'
                   '<!-- generated from data/answers.md -->\nno end\n')
        result = self.run_checker()
        self.assertEqual(result.returncode, 1)
        self.assertIn('page.md:1: data/none.md: no such file', result.stdout)
        self.assertIn('page.md:4: data/study.md: no heading "Nothing"', result.stdout)
        self.assertIn('page.md:6: a generated block from data/answers.md has no end line', result.stdout)

    def test_a_missing_page_exits_2(self):
        result = subprocess.run([sys.executable, CHECKER, '--root', self.root, 'nothing.md'], capture_output=True,
                                text=True)
        self.assertEqual(result.returncode, 2)


if __name__ == '__main__':
    unittest.main()

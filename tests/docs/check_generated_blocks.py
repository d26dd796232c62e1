#!/usr/bin/env python3
"""The generated blocks of the docs: each is the text of a file a command wrote, copied in, never
typed. A block is

  <!-- generated from docs/data/quickstart_10_seeds/answers.md -->
  ...the file's text...
  <!-- end of generated block -->

or, for one section of a Markdown file, `docs/data/X/study.md#Time to 90 % and stability`: the
lines under the heading `## Time to 90 % and stability` up to the next heading of that level.
The files are written by `cfsnav-study --study docs/data/X/study.pbtxt --results-only`.

  check_generated_blocks.py --root SRC [--fix] FILE...

Prints one line per stale or broken block (the file, the line and the source) and exits 1 when
there is one; --fix rewrites the stale blocks from their sources instead. Exit 2 for bad
arguments.
"""
import argparse
import os
import re
import sys

BEGIN = re.compile(r'^<!-- generated from (\S+?)(?:#(.+?))? -->$')
END = '<!-- end of generated block -->'


def source_text(root, path, heading):
    """The text a block copies, or an error line."""
    full = os.path.join(root, path)
    if not os.path.isfile(full):
        return None, f'{path}: no such file'
    with open(full, encoding='utf-8') as f:
        text = f.read()
    if heading is None:
        return text.rstrip('\n'), None
    lines = text.split('\n')
    for i, line in enumerate(lines):
        m = re.match(r'^(#+) (.*)$', line)
        if m and m.group(2) == heading:
            level = len(m.group(1))
            out = []
            for later in lines[i + 1:]:
                n = re.match(r'^(#+) ', later)
                if n and len(n.group(1)) <= level:
                    break
                out.append(later)
            return '\n'.join(out).strip('\n'), None
    return None, f'{path}: no heading "{heading}"'


def check(root, doc, fix):
    """Problems in `doc` (a path under root); with fix, stale blocks are rewritten."""
    with open(os.path.join(root, doc), encoding='utf-8') as f:
        lines = f.read().split('\n')
    problems, out, i, changed = [], [], 0, False
    while i < len(lines):
        line = lines[i]
        out.append(line)
        m = BEGIN.match(line)
        i += 1
        if not m:
            continue
        try:
            end = lines.index(END, i)
        except ValueError:
            problems.append(f'{doc}:{i}: a generated block from {m.group(1)} has no end line')
            break
        want, error = source_text(root, m.group(1), m.group(2))
        have = '\n'.join(lines[i:end]).strip('\n')
        where = m.group(1) + (f'#{m.group(2)}' if m.group(2) else '')
        if error:
            problems.append(f'{doc}:{i}: {error}')
            out.extend(lines[i:end])
        elif have != want:
            if fix:
                out.extend(want.split('\n'))
                changed = True
            else:
                problems.append(f'{doc}:{i}: the block from {where} is not its text (rerun with --fix)')
                out.extend(lines[i:end])
        else:
            out.extend(lines[i:end])
        i = end
    if fix and changed:
        with open(os.path.join(root, doc), 'w', encoding='utf-8') as f:
            f.write('\n'.join(out))
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--root', required=True, help='the source tree')
    parser.add_argument('--fix', action='store_true', help='rewrite stale blocks from their sources')
    parser.add_argument('docs', nargs='+', help='Markdown files, relative to --root')
    args = parser.parse_args()
    problems = []
    for doc in args.docs:
        if not os.path.isfile(os.path.join(args.root, doc)):
            print(f'{doc}: no such file under --root {args.root}', file=sys.stderr)
            return 2
        problems += check(args.root, doc, args.fix)
    for p in problems:
        print(p)
    print(f'generated blocks: {len(problems)} problem(s)' if problems else 'generated blocks: every one is its text')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())

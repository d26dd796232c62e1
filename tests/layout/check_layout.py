#!/usr/bin/env python3
"""The rooms' dependency rules (docs/architecture.md, Rooms), checked on the sources and on the
CMake targets' link dependencies.

  check_layout.py --root SRC --targets BUILD/layout/targets.tsv

Every `#include "..."` of a C++ source under a room must name a file of a room that room may
include (the file is looked up in the tree, then among the generated headers of idl/); every
`#include <...>` of Cyclone, EGL/GL, Embree, Bullet, OpenCV, cpp-httplib or the ONNX schema must be in the
one room that owns that library. targets.tsv (written by the top-level CMakeLists.txt at configure time: one
line per target: its CMake folder, its sources and its direct link dependencies; a target's room
is that of its sources) must keep the same rules between the targets of rooms. Prints one line per violation, naming the file and line (or the
target) and the rule; exit 1 when there is one, 0 otherwise, 2 for bad arguments.

Shared file names have one owner (OWNED_FILE_NAMES): a C++ source outside tests/ that spells one
as a path ("metrics.jsonl", or ".../metrics.jsonl", in a string literal) must be its owner;
everyone else calls the owner's path function.
"""
import argparse
import os
import re
import sys

# Room -> the rooms it may include besides itself. A room is the longest matching folder.
ALLOWED = {
    'idl': set(),
    'common/util': {'idl'},
    'common/config': {'common/util', 'idl'},
    'common/obs': {'common/util', 'idl'},
    'common/nn': {'common/util'},
    'common/policy': {'common/nn', 'common/obs', 'common/util', 'idl'},
    'common/dds': {'common/metrics', 'common/obs', 'common/util', 'idl'},
    'common/metrics': {'common/util'},
    'common/checkpoint': {'common/util', 'common/config', 'idl'},
    'common/stats': set(),
    'common/plot': {'common/metrics', 'common/stats', 'common/util'},
    'actor/env': {'common/util', 'common/config', 'common/obs', 'common/nn', 'common/metrics', 'common/checkpoint',
                  'common/plot', 'idl'},
    'actor/eval': {'actor/env', 'common/*', 'idl'},
    'actor': {'actor/env', 'common/*', 'idl'},
    'learner': {'common/*', 'idl'},
    'deploy': {'actor/eval', 'common/*', 'idl'},
    'flight': {'common/*', 'idl'},
    'tests': {'*'},
}
# Outside libraries and the folders whose sources may include them (tests may include all).
LIBRARY_OWNERS = [
    (re.compile(r'^dds/'), 'Cyclone DDS', {'common/dds'}),
    (re.compile(r'^(EGL|GL|GLES\d*)/'), 'EGL/OpenGL', {'actor/env/render'}),
    (re.compile(r'^embree\d*/'), 'Embree', {'actor/env/render'}),
    (re.compile(r'^(btBullet|Bullet|LinearMath/|BulletCollision/|BulletDynamics/)'), 'Bullet', {'actor/env'}),
    (re.compile(r'^opencv2/'), 'OpenCV', {'actor/env'}),
    (re.compile(r'^httplib\.h$'), 'cpp-httplib', {'learner'}),
    (re.compile(r'^onnx/'), 'the ONNX schema', {'flight'}),
]
# Link dependencies on outside libraries (CMake names or paths) and the targets that may link
# them directly (tests' targets may link all).
LINK_OWNERS = [
    (re.compile(r'CycloneDDS::'), 'Cyclone DDS', {'cfsnav_dds'}),
    (re.compile(r'OpenGL::'), 'EGL/OpenGL', {'cfsnav_env_render'}),
    (re.compile(r'(^|/)(lib)?embree\d*($|\.so)'), 'Embree', {'cfsnav_env_render'}),
    (re.compile(r'(^|/)lib(Bullet|LinearMath)'), 'Bullet', {'cfsnav_env'}),
    (re.compile(r'opencv_'), 'OpenCV', {'cfsnav_env_view'}),
    (re.compile(r'HTTPLIB'), 'cpp-httplib', {'cfsnav_dashboard'}),
]
# A file name that several modules write or read -> the one source that spells it.
OWNED_FILE_NAMES = {
    'metrics.jsonl': 'common/metrics/run_layout.cc',
    'eval.jsonl': 'common/metrics/run_layout.cc',
    'cfs_masks.jsonl': 'common/metrics/run_layout.cc',
    'config.pbtxt': 'common/metrics/run_layout.cc',
    'best.pb': 'common/checkpoint/checkpoint_store.cc',
    'study.pbtxt': 'actor/eval/study.cc',
    'study.json': 'actor/eval/study.cc',
    'study.csv': 'actor/eval/study.cc',
    'study.md': 'actor/eval/study.cc',
    'answers.md': 'actor/eval/study.cc',
    'results.json': 'actor/eval/report.cc',
    'results.csv': 'actor/eval/report.cc',
    'episodes.jsonl': 'actor/eval/report.cc',
}
STRING_LITERAL = re.compile(r'"((?:[^"\\\n]|\\.)*)"')
SOURCE_SUFFIXES = ('.h', '.cc', '.in')
SKIP_DIRS = {'.git', 'build', '__pycache__'}


def room_of(path):
    """The room of a path relative to the root: the longest folder named in ALLOWED."""
    parts = path.split('/')
    for n in range(len(parts) - 1, 0, -1):
        candidate = '/'.join(parts[:n])
        if candidate in ALLOWED:
            return candidate
    return None


def may_include(room, other):
    if other == room:
        return True
    allowed = ALLOWED[room]
    return '*' in allowed or other in allowed or (other.startswith('common/') and 'common/*' in allowed)


def idl_generated(name):
    """Whether `name` is a header generated from idl/ (protobuf's X.pb.h, idlc's X.h)."""
    return name.endswith('.pb.h') or re.fullmatch(r'[a-z_]+\.h', name) is not None


def sources(root):
    """(path relative to root, its room, its lines) of every C++ source in a room."""
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS and not d.startswith('build'))
        for name in sorted(files):
            if not name.endswith(SOURCE_SUFFIXES):
                continue
            path = os.path.relpath(os.path.join(folder, name), root)
            room = room_of(path)
            if room is None:
                continue
            with open(os.path.join(root, path), encoding='utf-8', errors='replace') as f:
                yield path, room, f.read().splitlines()


def check_includes(root):
    problems = []
    idl_stems = {os.path.splitext(f)[0] for f in os.listdir(os.path.join(root, 'idl'))}
    for path, room, lines in sources(root):
        for number, line in enumerate(lines, 1):
            m = re.match(r'\s*#\s*include\s*([<"])([^>"]+)[>"]', line)
            if not m:
                continue
            where = f'{path}:{number}'
            target = m.group(2)
            if m.group(1) == '<':
                for pattern, library, owners in LIBRARY_OWNERS:
                    if pattern.search(target) and room != 'tests' and \
                            not any(path.startswith(owner + '/') for owner in owners):
                        problems.append(f'{where}: includes <{target}>: only {" and ".join(sorted(owners))} '
                                        f'may include {library}')
                continue
            beside = os.path.normpath(os.path.join(os.path.dirname(path), target))
            if os.path.exists(os.path.join(root, target)):
                other = room_of(target)
            elif os.path.exists(os.path.join(root, beside)):
                other = room_of(beside)
            elif idl_generated(target) and target.split('.')[0] in idl_stems:
                other = 'idl'
            elif target.startswith(('common/', 'actor/', 'learner/', 'deploy/')) and \
                    os.path.exists(os.path.join(root, target + '.in')):
                other = room_of(target)  # configured at build time from a .in beside it
            else:
                problems.append(f'{where}: includes "{target}", which is no file of the tree or of idl/')
                continue
            if other is None:
                problems.append(f'{where}: includes "{target}", which belongs to no room')
            elif not may_include(room, other):
                problems.append(f'{where}: {room}/ includes "{target}" ({other}/): {room}/ may include '
                                f'{", ".join(sorted(ALLOWED[room])) or "nothing"}')
    return problems


def check_owned_names(root):
    problems = []
    for path, room, lines in sources(root):
        if room == 'tests':
            continue
        for number, line in enumerate(lines, 1):
            code = line.split('//', 1)[0] if line.lstrip().startswith('//') else line
            for literal in STRING_LITERAL.findall(code):
                for owned, owner in OWNED_FILE_NAMES.items():
                    if (literal == owned or literal.endswith('/' + owned)) and path != owner:
                        problems.append(f'{path}:{number}: spells "{owned}": only {owner} may; call its path '
                                        'function')
    return problems


def check_targets(root, targets_file):
    """targets.tsv: target<TAB>CMake folder<TAB>sources<TAB>link dependencies, lists ';'-separated."""
    problems = []
    room_of_target = {}
    rows = []
    with open(targets_file, encoding='utf-8') as f:
        for line in f.read().splitlines():
            fields = line.split('\t')
            if len(fields) != 4:
                continue
            target, folder, sources, links = fields
            room = None
            for source in [s for s in sources.split(';') if s] or ['x']:
                rel = os.path.relpath(os.path.join(folder, source), root)
                if not rel.startswith('..'):
                    room = room_of(rel)
                    break
            room_of_target[target] = room
            rows.append((target, room, [d for d in links.split(';') if d]))
    if not rows:
        return [f'{targets_file}: no targets listed (configure the build tree first)']
    for target, room, deps in rows:
        if room is None:
            continue
        for dep in deps:
            dep = re.sub(r'^\$<LINK_ONLY:(.*)>$', r'\1', dep)
            if dep in room_of_target:
                other = room_of_target[dep]
                if other is not None and not may_include(room, other):
                    problems.append(f'target {target} ({room}/) links {dep} ({other}/): {room}/ may depend on '
                                    f'{", ".join(sorted(ALLOWED[room])) or "nothing"}')
                continue
            for pattern, library, owners in LINK_OWNERS:
                if pattern.search(dep) and room != 'tests' and target not in owners:
                    problems.append(f'target {target} ({room}/) links {dep}: only {" and ".join(sorted(owners))} '
                                    f'may link {library}')
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--root', required=True, help='the source tree')
    parser.add_argument('--targets', required=True, help='targets.tsv of a configured build tree')
    args = parser.parse_args()
    if not os.path.isdir(os.path.join(args.root, 'idl')):
        print(f'--root {args.root}: not a cfsnav source tree (no idl/)', file=sys.stderr)
        return 2
    if not os.path.isfile(args.targets):
        print(f'--targets {args.targets}: no such file', file=sys.stderr)
        return 2
    problems = check_includes(args.root) + check_owned_names(args.root) + check_targets(args.root, args.targets)
    for p in problems:
        print(p)
    print(f'layout: {len(problems)} violation(s)' if problems else 'layout: every include, link and shared file name follows the rules')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())

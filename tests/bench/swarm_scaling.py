#!/usr/bin/env python3
"""How far one learner scales on the Docker Swarm stack (deploy/stack.yml): one learner, and
the actors scaled through --actors (1, 2, 4, 8, 16 by default) while it trains. Per count, once
every actor is live and --settle seconds have passed, the learner's /api/status is sampled
every 5 s for --window seconds, and the table gets:
  updates/s and ingest (UAV steps/s accepted) over the window;
  policy lag: the learner's policy version minus each live actor's, mean (and largest) over
    samples and actors;
  broadcast latency: an actor's time from the learner's publish to its receipt of the newest
    policy, ms, mean (and largest) over samples and actors;
  held back: the share of the actors' time their writes waited on the learner's rate limiter
    (the actors' seconds_held_back over the window);
  the trainer thread's time waiting for data (learner_seconds_wait) and broadcasting;
  batches refused over the window (must be 0);
  the learner's and the actors' CPU (docker stats).
This engine must not be in a swarm: the script makes its own on loopback and leaves it.
Progress lines on stderr; the table on stdout and in --out/scaling.md, the samples in
--out/samples.jsonl.

    tests/bench/swarm_scaling.py [--actors 1,2,4,8,16] [--settle 30] [--window 60] [--out runs/swarm-scaling]
"""
import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import time
import urllib.request

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
STACK = 'cfsnavscale'


def log(message):
    print(f'[swarm_scaling {time.strftime("%H:%M:%S")}] {message}', file=sys.stderr, flush=True)


def run(*args, check=True, env=None):
    return subprocess.run(args, check=check, capture_output=True, text=True, env=env, cwd=REPO).stdout.strip()


class Learner:
    def __init__(self, port, token):
        self.url = f'http://127.0.0.1:{port}/api/status'
        self.token = token

    def status(self):
        request = urllib.request.Request(self.url, headers={'Authorization': f'Bearer {self.token}'})
        try:
            with urllib.request.urlopen(request, timeout=5) as response:
                return json.load(response)
        except (OSError, ValueError):
            return None


def live(status):
    return [a for a in (status or {}).get('actors', []) if a['state'] == 'live']


def wait_for(what, seconds, predicate):
    deadline = time.time() + seconds
    while time.time() < deadline:
        if predicate():
            return
        time.sleep(2)
    raise SystemExit(f'swarm_scaling: timed out after {seconds} s waiting for {what}')


def container_cpu():
    """CPU % per container of the stack's services (docker stats, one sample)."""
    out = run('docker', 'stats', '--no-stream', '--format', '{{.Name}} {{.CPUPerc}}')
    learner, actors = 0.0, []
    for line in out.splitlines():
        name, cpu = line.rsplit(' ', 1)
        value = float(cpu.rstrip('%') or 0)
        if name.startswith(f'{STACK}_learner.'):
            learner = value
        elif name.startswith(f'{STACK}_actor.'):
            actors.append(value)
    return learner, actors


def measure(learner, n, settle, window, samples_out):
    log(f'{n} actors: scaling')
    run(os.path.join(REPO, 'deploy', 'swarm.sh'), 'scale', '--name', STACK, str(n))
    wait_for(f'{n} live actors', 600, lambda: len(live(learner.status())) == n)
    log(f'{n} actors live; settling {settle} s')
    time.sleep(settle)
    samples, cpu = [], []
    end = time.time() + window
    while True:
        s = learner.status()
        if s and s.get('status'):
            s['t'] = time.time()
            samples.append(s)
            samples_out.write(json.dumps({'actors': n, 'sample': s}) + '\n')
        cpu.append(container_cpu())
        if time.time() >= end:
            break
        time.sleep(5)
    first, last = samples[0], samples[-1]
    dt = last['t'] - first['t']
    a, b = first['status'], last['status']
    lags, latencies = [], []
    for s in samples:
        version = s['status']['policy_version']
        for actor in live(s):
            lags.append(version - actor['policy_version'])
            if actor['policy_latency_ms'] is not None:
                latencies.append(actor['policy_latency_ms'])
    held = 0.0
    ids = set(a.get('per_actor', {})) & set(b.get('per_actor', {}))
    for i in ids:
        held += b['per_actor'][i].get('seconds_held_back', 0) - a['per_actor'][i].get('seconds_held_back', 0)
    learner_cpu = sum(c[0] for c in cpu) / len(cpu)
    actor_cpu = sum(sum(c[1]) / max(len(c[1]), 1) for c in cpu) / len(cpu)
    return {
        'actors': n,
        'updates_per_s': (b['update'] - a['update']) / dt,
        'steps_per_s': (b['env_steps'] - a['env_steps']) / dt,
        'lag_mean': sum(lags) / len(lags), 'lag_max': max(lags),
        'latency_mean_ms': sum(latencies) / len(latencies), 'latency_max_ms': max(latencies),
        'held_back': held / (dt * len(ids)) if ids else float('nan'),
        'wait_share': (b['learner_seconds_wait'] - a['learner_seconds_wait']) / dt,
        'broadcast_share': (b['learner_seconds_broadcast'] - a['learner_seconds_broadcast']) / dt,
        'refused': b['refused'] - a['refused'],
        'learner_cpu': learner_cpu, 'actor_cpu': actor_cpu, 'window_s': dt,
    }


def table(rows):
    lines = ['| actors | updates/s | ingest (UAV steps/s) | policy lag, versions: mean / max | '
             'broadcast latency ms: mean / max | actors held back | trainer waiting for data | '
             'trainer broadcasting | refused | CPU %: learner / each actor |',
             '|---|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        lines.append(f"| {r['actors']} | {r['updates_per_s']:.1f} | {r['steps_per_s']:.0f} | "
                     f"{r['lag_mean']:.2f} / {r['lag_max']} | {r['latency_mean_ms']:.1f} / {r['latency_max_ms']:.1f} | "
                     f"{100 * r['held_back']:.0f} % | {100 * r['wait_share']:.0f} % | {100 * r['broadcast_share']:.1f} % | "
                     f"{r['refused']:.0f} | {r['learner_cpu']:.0f} / {r['actor_cpu']:.0f} |")
    return '\n'.join(lines) + '\n'


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--actors', default='1,2,4,8,16')
    parser.add_argument('--settle', type=float, default=30)
    parser.add_argument('--window', type=float, default=60)
    parser.add_argument('--config', default='configs/quickstart.pbtxt')
    parser.add_argument('--out', default='runs/swarm-scaling')
    args = parser.parse_args()
    try:
        counts = [int(c) for c in args.actors.split(',')]
        assert counts and all(c >= 1 for c in counts)
    except (ValueError, AssertionError):
        parser.error(f'--actors "{args.actors}": a list of whole numbers, 1 or more')
    if run('docker', 'info', '-f', '{{.Swarm.LocalNodeState}}') != 'inactive':
        raise SystemExit('swarm_scaling: this engine is in a swarm already; the script makes and leaves its own')
    os.makedirs(args.out, exist_ok=True)
    work = tempfile.mkdtemp()
    token = f'token-{os.getpid()}-{random.randrange(1 << 30)}'
    with open(os.path.join(work, 'token'), 'w') as f:
        f.write(token + '\n')
    port = 20000 + random.randrange(20000)
    env = dict(os.environ, CFSNAV_DASHBOARD_PORT=str(port), CFSNAV_CONFIG=args.config)
    run('docker', 'swarm', 'init', '--advertise-addr', '127.0.0.1')
    rows = []
    try:
        run('docker', 'node', 'update', '--label-add', 'cfsnav.learner=true', run('docker', 'info', '-f', '{{.Swarm.NodeID}}'))
        run(os.path.join(REPO, 'deploy', 'swarm.sh'), 'secrets', '--token', os.path.join(work, 'token'))
        # No end to the run while it is measured (the quick start stops at 10000 updates).
        run(os.path.join(REPO, 'deploy', 'swarm.sh'), 'deploy', '--name', STACK, '--actors', str(counts[0]),
            '--set', 'learner.max_updates=0', env=env)
        learner = Learner(port, token)
        wait_for('the learner training', 600, lambda: (learner.status() or {}).get('status') is not None)
        with open(os.path.join(args.out, 'samples.jsonl'), 'w') as samples_out:
            for n in counts:
                row = measure(learner, n, args.settle, args.window, samples_out)
                rows.append(row)
                log(f"{n} actors: {row['updates_per_s']:.1f} updates/s, {row['steps_per_s']:.0f} steps/s, "
                    f"lag {row['lag_mean']:.2f}, latency {row['latency_mean_ms']:.1f} ms, "
                    f"held back {100 * row['held_back']:.0f} %, refused {row['refused']:.0f}")
    finally:
        run('docker', 'stack', 'rm', STACK, check=False)
        run('docker', 'swarm', 'leave', '--force', check=False)
        time.sleep(10)
        run('docker', 'volume', 'rm', f'{STACK}_runs', check=False)
    text = table(rows)
    with open(os.path.join(args.out, 'scaling.md'), 'w') as f:
        f.write(f'Command: tests/bench/swarm_scaling.py --actors {args.actors} --settle {args.settle:g} '
                f'--window {args.window:g} --config {args.config}\n\n' + text)
    with open(os.path.join(args.out, 'scaling.json'), 'w') as f:
        json.dump(rows, f, indent=1)
    print(text)
    return 1 if any(r['refused'] > 0 for r in rows) else 0


if __name__ == '__main__':
    sys.exit(main())

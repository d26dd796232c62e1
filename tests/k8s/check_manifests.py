#!/usr/bin/python3
"""deploy/k8s checked without a cluster: `kubectl kustomize` renders it, and every object is
read strictly against the Kubernetes API's own types (Debian's python3-kubernetes, whose models
are generated from the API's OpenAPI schema): an unknown field, a value of the wrong type, a
missing required field or a bad enum value fails, naming the object and the field's path. Then
cfsnav's own rules: every container unprivileged (non-root, read-only root, no capabilities, no
privilege escalation) with CPU and memory requests; the learner a StatefulSet of one with a
claim, its probes `cfsnav-entry probe` (/api/status with the token); selectors that select
their pods; the dashboard token only by reference to a Secret, never a value; the DDS peer a
Service of these manifests with the discovery port; each config path one that exists.

    tests/k8s/check_manifests.py [--root REPO] [--rendered FILE]

Exit 0 when all pass, 1 with one line per finding, 77 (skipped) without kubectl or
python3-kubernetes. --rendered reads an already rendered file (the self-test's)."""
import argparse
import os
import re
import subprocess
import sys

try:
    import yaml
    import kubernetes.client as k8s
except ImportError as e:  # Debian's python3-yaml and python3-kubernetes (deploy/setup.sh)
    print(f'check_manifests: skipped: {e} (apt-get install python3-kubernetes python3-yaml)')
    sys.exit(77)

PRIMITIVES = {'str': str, 'int': int, 'bool': bool, 'float': (int, float), 'object': object}


def model_class(api_version, kind):
    """The python3-kubernetes model of apiVersion/kind: V1StatefulSet for apps/v1 StatefulSet."""
    version = api_version.split('/')[-1]
    return getattr(k8s, version[0].upper() + version[1:] + kind, None)


def build(value, type_name, path, findings):
    """value read as type_name (a model or an OpenAPI type string); findings gets each error."""
    if value is None:
        return None
    if type_name.startswith('list['):
        if not isinstance(value, list):
            findings.append(f'{path}: a list expected, got {type(value).__name__}')
            return None
        return [build(v, type_name[5:-1], f'{path}[{i}]', findings) for i, v in enumerate(value)]
    if type_name.startswith('dict('):
        if not isinstance(value, dict):
            findings.append(f'{path}: a map expected, got {type(value).__name__}')
            return None
        inner = type_name[type_name.index(',') + 1:-1].strip()
        return {key: build(v, inner, f'{path}.{key}', findings) for key, v in value.items()}
    if type_name == 'datetime':
        return value
    if type_name in PRIMITIVES:
        expected = PRIMITIVES[type_name]
        # YAML's booleans are ints in Python: a bool where an int is meant is still wrong.
        if not isinstance(value, expected) or (type_name in ('int', 'float') and isinstance(value, bool)):
            findings.append(f'{path}: {type_name} expected, got {type(value).__name__} {value!r}')
        return value
    cls = getattr(k8s, type_name, None)
    if cls is None:
        findings.append(f'{path}: no model {type_name} in python3-kubernetes')
        return None
    if not isinstance(value, dict):
        findings.append(f'{path}: an object ({type_name}) expected, got {type(value).__name__}')
        return None
    by_key = {key: attr for attr, key in cls.attribute_map.items()}
    kwargs = {}
    for key, v in value.items():
        attr = by_key.get(key)
        if attr is None:
            findings.append(f'{path}.{key}: no such field in {type_name}')
            continue
        kwargs[attr] = build(v, cls.openapi_types[attr], f'{path}.{key}', findings)
    try:  # the model's setters check required fields and enums
        return cls(**kwargs)
    except (ValueError, TypeError) as e:
        findings.append(f'{path}: {e}')
        return None


def check_types(docs):
    findings = []
    for doc in docs:
        name = f"{doc.get('kind')}/{doc.get('metadata', {}).get('name')}"
        cls = model_class(doc.get('apiVersion', ''), doc.get('kind', ''))
        if cls is None:
            findings.append(f"{name}: no model for apiVersion {doc.get('apiVersion')!r} kind {doc.get('kind')!r}")
            continue
        build(doc, cls.__name__, name, findings)
    return findings


def pod_specs(docs):
    """(object name, its kind, its pod template) of every workload."""
    for doc in docs:
        if doc['kind'] in ('StatefulSet', 'Deployment'):
            yield f"{doc['kind']}/{doc['metadata']['name']}", doc['kind'], doc['spec']['template']


def check_rules(docs, root):
    findings = []
    services = {d['metadata']['name']: d for d in docs if d['kind'] == 'Service'}
    for name, kind, template in pod_specs(docs):
        spec, labels = template['spec'], template['metadata'].get('labels', {})
        owner = next(d for d in docs if f"{d['kind']}/{d['metadata']['name']}" == name)
        selected = owner['spec']['selector'].get('matchLabels', {})
        if not selected or any(labels.get(k) != v for k, v in selected.items()):
            findings.append(f'{name}: its selector {selected} does not select its pods {labels}')
        pod_security = spec.get('securityContext', {})
        if pod_security.get('runAsNonRoot') is not True or not pod_security.get('runAsUser'):
            findings.append(f'{name}: the pod must set runAsNonRoot and runAsUser')
        for c in spec['containers']:
            where = f"{name} container {c['name']}"
            security = c.get('securityContext', {})
            if security.get('readOnlyRootFilesystem') is not True:
                findings.append(f'{where}: readOnlyRootFilesystem must be true')
            if security.get('allowPrivilegeEscalation') is not False:
                findings.append(f'{where}: allowPrivilegeEscalation must be false')
            if security.get('capabilities', {}).get('drop') != ['ALL']:
                findings.append(f'{where}: capabilities must drop ALL')
            requests = c.get('resources', {}).get('requests', {})
            for resource in ('cpu', 'memory'):
                if resource not in requests:
                    findings.append(f'{where}: no {resource} request')
            for env in c.get('env', []):
                if re.search(r'token|key|password', env['name'], re.I) and 'value' in env:
                    findings.append(f"{where}: env {env['name']} holds a value (a secret goes by secretKeyRef)")
                if env['name'] == 'CFSNAV_CONFIG' and not os.path.isfile(os.path.join(root, env['value'])):
                    findings.append(f"{where}: CFSNAV_CONFIG {env['value']!r} is no file of the repository")
                if env['name'] == 'CFSNAV_DDS_PEER':
                    peer = services.get(env['value'])
                    ports = [(p.get('port'), p.get('protocol')) for p in (peer or {}).get('spec', {}).get('ports', [])]
                    if peer is None or (7410, 'UDP') not in ports:
                        findings.append(f"{where}: CFSNAV_DDS_PEER {env['value']!r} is no Service here with UDP port 7410")
        if kind == 'StatefulSet':
            if owner['spec'].get('replicas') != 1:
                findings.append(f'{name}: one learner per run directory (replicas 1)')
            if not owner['spec'].get('volumeClaimTemplates'):
                findings.append(f'{name}: no volumeClaimTemplates (the run directory)')
            headless = services.get(owner['spec'].get('serviceName'))
            if headless is None or headless['spec'].get('clusterIP') != 'None':
                findings.append(f"{name}: serviceName {owner['spec'].get('serviceName')!r} is no headless Service here")
            learner = next((c for c in spec['containers'] if c['name'] == 'learner'), None)
            if learner is None:
                findings.append(f'{name}: no container "learner"')
            else:
                for probe in ('startupProbe', 'readinessProbe', 'livenessProbe'):
                    command = learner.get(probe, {}).get('exec', {}).get('command')
                    if command != ['cfsnav-entry', 'probe']:
                        findings.append(f'{name}: the learner\'s {probe} must run cfsnav-entry probe, not {command}')
                mounts = {m['name'] for m in learner.get('volumeMounts', [])}
                secrets = {v['name'] for v in spec.get('volumes', []) if 'secret' in v}
                if not mounts & secrets:
                    findings.append(f'{name}: the learner mounts no Secret (its dashboard token)')
    for doc in docs:
        if doc['kind'] == 'Secret' and (doc.get('data') or doc.get('stringData')):
            findings.append(f"Secret/{doc['metadata']['name']}: a secret's value in the manifests")
    return findings


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('--root', default=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
    parser.add_argument('--rendered')
    args = parser.parse_args()
    if args.rendered:
        with open(args.rendered) as f:
            text = f.read()
    else:
        try:
            text = subprocess.run(['kubectl', 'kustomize', os.path.join(args.root, 'deploy', 'k8s')],
                                  check=True, capture_output=True, text=True).stdout
        except FileNotFoundError:
            print('check_manifests: skipped: no kubectl')
            return 77
        except subprocess.CalledProcessError as e:
            print(f'check_manifests: kubectl kustomize deploy/k8s failed: {e.stderr.strip()}')
            return 1
    docs = [d for d in yaml.safe_load_all(text) if d]
    findings = check_types(docs)
    if not findings:  # the rules read fields the types have vouched for
        findings = check_rules(docs, args.root)
    for f in findings:
        print(f'check_manifests: {f}')
    if findings:
        return 1
    kinds = ', '.join(sorted({d['kind'] for d in docs}))
    print(f'check_manifests: {len(docs)} objects ({kinds}) match the API\'s types and cfsnav\'s rules')
    return 0


if __name__ == '__main__':
    sys.exit(main())

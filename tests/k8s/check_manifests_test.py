#!/usr/bin/python3
"""check_manifests.py on deploy/k8s as rendered, and on copies with one fault each: each fault
is found and named by its object and field, and the rendering itself passes."""
import copy
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, '..', '..')
CHECKER = os.path.join(HERE, 'check_manifests.py')

try:
    import yaml
    import kubernetes.client  # noqa: F401 (the checker's dependency: skipped without it)
    RENDERED = subprocess.run(['kubectl', 'kustomize', os.path.join(ROOT, 'deploy', 'k8s')], check=True,
                              capture_output=True, text=True).stdout
except (ImportError, FileNotFoundError) as e:
    print(f'check_manifests_test: skipped: {e}')
    sys.exit(77)


def find(docs, kind, name=None):
    return next(d for d in docs if d['kind'] == kind and (name is None or d['metadata']['name'] == name))


def learner_container(docs):
    return find(docs, 'StatefulSet')['spec']['template']['spec']['containers'][0]


def actor_container(docs):
    return find(docs, 'Deployment')['spec']['template']['spec']['containers'][0]


def set_env(container, name, value):
    container['env'] = [e for e in container['env'] if e['name'] != name] + [{'name': name, 'value': value}]


class CheckManifestsTest(unittest.TestCase):
    def run_checker(self, docs):
        with tempfile.NamedTemporaryFile('w', suffix='.yaml') as f:
            yaml.safe_dump_all(docs, f)
            f.flush()
            out = subprocess.run([CHECKER, '--root', ROOT, '--rendered', f.name], capture_output=True, text=True)
        return out.returncode, out.stdout

    def assert_finds(self, mutate, *expected):
        docs = copy.deepcopy(self.docs)
        mutate(docs)
        code, out = self.run_checker(docs)
        self.assertEqual(code, 1, out)
        for text in expected:
            self.assertIn(text, out)

    def setUp(self):
        self.docs = [d for d in yaml.safe_load_all(RENDERED) if d]

    def test_the_manifests_pass(self):
        code, out = self.run_checker(self.docs)
        self.assertEqual(code, 0, out)
        self.assertIn('match the API\'s types', out)

    def test_an_unknown_field(self):
        self.assert_finds(lambda d: find(d, 'StatefulSet')['spec'].update(replica=1),
                          'StatefulSet/cfsnav-learner.spec.replica: no such field in V1StatefulSetSpec')

    def test_a_value_of_the_wrong_type(self):
        self.assert_finds(lambda d: find(d, 'Deployment')['spec'].update(replicas='2'),
                          'Deployment/cfsnav-actor.spec.replicas: int expected, got str')

    def test_a_missing_required_field(self):
        self.assert_finds(lambda d: actor_container(d).pop('name'), 'Invalid value for `name`, must not be `None`')

    def test_a_writable_root(self):
        self.assert_finds(lambda d: actor_container(d)['securityContext'].pop('readOnlyRootFilesystem'),
                          'container actor: readOnlyRootFilesystem must be true')

    def test_no_memory_request(self):
        self.assert_finds(lambda d: learner_container(d)['resources']['requests'].pop('memory'),
                          'container learner: no memory request')

    def test_a_token_written_into_the_manifest(self):
        self.assert_finds(lambda d: set_env(learner_container(d), 'DASHBOARD_TOKEN', 'abc'),
                          'env DASHBOARD_TOKEN holds a value')

    def test_a_probe_that_is_not_cfsnav_entry(self):
        def http_probe(docs):
            learner_container(docs)['livenessProbe'] = {'httpGet': {'path': '/api/status', 'port': 8080}}
        self.assert_finds(http_probe, "livenessProbe must run cfsnav-entry probe")

    def test_an_unknown_dds_peer(self):
        self.assert_finds(lambda d: set_env(actor_container(d), 'CFSNAV_DDS_PEER', 'nobody'),
                          "CFSNAV_DDS_PEER 'nobody' is no Service here")

    def test_a_config_that_does_not_exist(self):
        self.assert_finds(lambda d: set_env(actor_container(d), 'CFSNAV_CONFIG', 'configs/none.pbtxt'),
                          "CFSNAV_CONFIG 'configs/none.pbtxt' is no file")

    def test_a_selector_that_misses_its_pods(self):
        self.assert_finds(lambda d: find(d, 'Deployment')['spec']['selector']['matchLabels'].update(x='y'),
                          'Deployment/cfsnav-actor: its selector')

    def test_two_learners(self):
        self.assert_finds(lambda d: find(d, 'StatefulSet')['spec'].update(replicas=2), 'replicas 1')


if __name__ == '__main__':
    unittest.main()

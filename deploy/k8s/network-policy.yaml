# Who may talk to whom (enforced by Calico, Cilium and other policy engines; Flannel alone
# enforces none). DDS is unicast UDP: actors reach the learner's discovery and data ports
# (participant index 0 in domain 0: 7410, 7411; the announcements to indices 1-3 go to
# 7412-7416 and find nothing) and the learner reaches the actors' (7410, 7411: its policy
# broadcasts and replies). The dashboard (TCP 8080, token-guarded) from inside the namespace.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: cfsnav-learner
spec:
  podSelector:
    matchLabels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: learner}
  policyTypes: [Ingress]
  ingress:
    - from:
        - podSelector:
            matchLabels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: actor}
      ports:
        - {protocol: UDP, port: 7410}
        - {protocol: UDP, port: 7411}
    - from:
        - podSelector: {}
      ports:
        - {protocol: TCP, port: 8080}
---
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: cfsnav-actor
spec:
  podSelector:
    matchLabels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: actor}
  policyTypes: [Ingress]
  ingress:
    - from:
        - podSelector:
            matchLabels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: learner}
      ports:
        - {protocol: UDP, port: 7410}
        - {protocol: UDP, port: 7411}

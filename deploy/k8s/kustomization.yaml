# cfsnav on Kubernetes: kubectl apply -k deploy/k8s (README, "Kubernetes"). Before it:
#   kubectl create namespace cfsnav
#   kubectl -n cfsnav create secret generic cfsnav-dashboard-token --from-file=token=secrets/token
# and the image where the nodes find it (the images entry below names another registry).
# What was checked here, and what was not (no cluster): README.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: cfsnav
labels:
  - pairs:
      app.kubernetes.io/part-of: cfsnav
resources:
  - namespace.yaml
  - learner.yaml
  - actor.yaml
  - network-policy.yaml
images:
  - name: cfsnav
    newName: cfsnav
    newTag: latest

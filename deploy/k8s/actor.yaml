# The actors: a Deployment you scale (kubectl -n cfsnav scale deployment/cfsnav-actor
# --replicas=N). Each pod takes its actor id from a hash of its name (cfsnav-entry actor:
# --actor-id-from-host), so a replaced pod is a new actor. A rolling update starts each new
# pod before it stops an old one: the learner is never short of actors. Plain DDS: DDS
# Security needs one identity per actor id, which a Deployment's pods cannot be given (the
# swarm stack's --secure can: README).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: cfsnav-actor
  labels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: actor}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: actor}
  strategy:
    type: RollingUpdate
    rollingUpdate: {maxSurge: 1, maxUnavailable: 0}
  template:
    metadata:
      labels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: actor}
    spec:
      terminationGracePeriodSeconds: 30  # its last batch flushed
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: actor
          image: cfsnav
          imagePullPolicy: IfNotPresent
          command: ["cfsnav-entry", "actor"]
          env:
            - {name: CFSNAV_CONFIG, value: configs/quickstart.pbtxt}
            - {name: CYCLONEDDS_URI, value: file:///opt/cfsnav/deploy/cyclonedds-containers.xml}
            - {name: CFSNAV_DDS_PEER, value: cfsnav-learner}
          resources:
            requests: {cpu: "1", memory: 1Gi}
            limits: {memory: 4Gi}
          securityContext:
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: tmp, mountPath: /tmp}
      volumes:
        - name: tmp
          emptyDir: {medium: Memory, sizeLimit: 256Mi}

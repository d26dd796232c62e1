# The learner: a StatefulSet of one pod, its run directory on a PersistentVolumeClaim (a new
# pod on another node finds the checkpoint and replay there), the validator beside it in the
# same pod (it reads the run directory: the claim is ReadWriteOnce). Probes run
# `cfsnav-entry probe`: /api/status with the token, from inside the pod (an httpGet probe
# would need the token written into this file).
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: cfsnav-learner
  labels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: learner}
spec:
  replicas: 1  # one learner per run directory: never more
  serviceName: cfsnav-learner
  selector:
    matchLabels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: learner}
  updateStrategy:
    type: RollingUpdate
  template:
    metadata:
      labels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: learner}
    spec:
      terminationGracePeriodSeconds: 60  # a final checkpoint before the pod goes
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001  # the claim's files, and the token's group
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: learner
          image: cfsnav
          imagePullPolicy: IfNotPresent
          command: ["cfsnav-entry", "learner"]
          env: &environment
            - {name: CFSNAV_CONFIG, value: configs/quickstart.pbtxt}
            - {name: CYCLONEDDS_URI, value: file:///opt/cfsnav/deploy/cyclonedds-containers.xml}
            - {name: CFSNAV_DDS_PEER, value: cfsnav-learner}
          ports:
            - {name: dashboard, containerPort: 8080, protocol: TCP}
            - {name: dds-discovery, containerPort: 7410, protocol: UDP}
            - {name: dds-data, containerPort: 7411, protocol: UDP}
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {memory: 8Gi}
          startupProbe:  # restoring a large replay takes a while
            exec: {command: ["cfsnav-entry", "probe"]}
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 30
          readinessProbe:
            exec: {command: ["cfsnav-entry", "probe"]}
            periodSeconds: 10
            timeoutSeconds: 5
          livenessProbe:
            exec: {command: ["cfsnav-entry", "probe"]}
            periodSeconds: 20
            timeoutSeconds: 5
            failureThreshold: 3
          securityContext: &restricted
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: runs, mountPath: /runs}
            - {name: tmp, mountPath: /tmp}
            - {name: dashboard-token, mountPath: /run/secrets, readOnly: true}
        - name: validator
          # cfsnav-launch --validate-only on the run directory (deploy/validation_runner.h); a
          # config without validation (eval.every_updates 0) ends it, and then it idles.
          image: cfsnav
          imagePullPolicy: IfNotPresent
          command: ["sh", "-c", "cfsnav-entry validator && exec sleep infinity"]
          env: *environment
          resources:
            requests: {cpu: "1", memory: 1Gi}
            limits: {memory: 4Gi}
          securityContext: *restricted
          volumeMounts:
            - {name: runs, mountPath: /runs}
            - {name: tmp, mountPath: /tmp}
      volumes:
        - name: tmp
          emptyDir: {medium: Memory, sizeLimit: 256Mi}
        - name: dashboard-token
          secret:
            secretName: cfsnav-dashboard-token  # key "token": kubectl create secret (kustomization.yaml)
            items: [{key: token, path: dashboard_token}]
            defaultMode: 0440  # root's file, the pods' group (fsGroup) may read it
  volumeClaimTemplates:
    - metadata:
        name: runs
      spec:
        accessModes: [ReadWriteOnce]
        resources:
          requests: {storage: 20Gi}
---
# The StatefulSet's own (headless) Service, and the actors' DDS peer (CFSNAV_DDS_PEER,
# deploy/cyclonedds-containers.xml): its name resolves to the learner pod's address once the
# pod is ready. A replaced pod has a new address: the actors' entry restarts each actor
# when the name moves (deploy/entry.sh). The discovery and data ports of participant index 0.
apiVersion: v1
kind: Service
metadata:
  name: cfsnav-learner
  labels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: learner}
spec:
  clusterIP: None
  selector: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: learner}
  ports:
    - {name: dds-discovery, port: 7410, protocol: UDP}
    - {name: dds-data, port: 7411, protocol: UDP}
---
# The dashboard and /metrics inside the cluster (kubectl -n cfsnav port-forward
# svc/cfsnav-dashboard 8080, then http://127.0.0.1:8080/#token=...).
apiVersion: v1
kind: Service
metadata:
  name: cfsnav-dashboard
  labels: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: learner}
spec:
  selector: {app.kubernetes.io/name: cfsnav, app.kubernetes.io/component: learner}
  ports:
    - {name: dashboard, port: 8080, targetPort: dashboard, protocol: TCP}

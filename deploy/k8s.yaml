# hplsv on Kubernetes: plan replicas behind a Service, one trainer, one shared models volume.
# The volume must be ReadWriteMany (NFS, CephFS, EFS, Filestore...): every pod reads it, the
# trainer and authorised writes (promote, delete, maps) write it. See docs/deploy.md.
apiVersion: v1
kind: PersistentVolumeClaim
metadata: {name: hplsv-models}
spec:
  accessModes: [ReadWriteMany]
  resources: {requests: {storage: 2Gi}}
---
apiVersion: v1
kind: Secret
metadata: {name: hplsv-admin}
stringData: {token: "replace-with-a-long-random-string"}
---
apiVersion: apps/v1
kind: Deployment
metadata: {name: hplsv-plan}
spec:
  replicas: 2
  selector: {matchLabels: {app: hplsv, role: plan}}
  template:
    metadata:
      labels: {app: hplsv, role: plan}
      annotations: {prometheus.io/scrape: "true", prometheus.io/port: "8080", prometheus.io/path: /metrics}
    spec:
      securityContext: {runAsNonRoot: true, runAsUser: 10001, fsGroup: 10001}
      initContainers:
        # the first pod to start on an empty volume seeds it with the bundled models
        - name: seed-models
          image: hplsv:latest
          command: ["sh", "-c", "[ -e /data/DEFAULT ] || cp -a /srv/hplsv/models/. /data/"]
          volumeMounts: [{name: models, mountPath: /data}]
      containers:
        - name: hplsv
          image: hplsv:latest
          args: ["serve"]
          env:
            - {name: HPLSV_MAX_TRAINING_JOBS, value: "0"}
            - {name: HPLSV_MODELS_POLL_MS, value: "2000"}
            - name: HPLSV_ADMIN_TOKEN
              valueFrom: {secretKeyRef: {name: hplsv-admin, key: token}}
          ports: [{containerPort: 8080, name: http}]
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 5
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {memory: 4Gi}
          volumeMounts: [{name: models, mountPath: /srv/hplsv/models}]
      volumes:
        - name: models
          persistentVolumeClaim: {claimName: hplsv-models}
---
apiVersion: v1
kind: Service
metadata: {name: hplsv}
spec:
  selector: {app: hplsv, role: plan}
  ports: [{port: 80, targetPort: http, name: http}]
---
# Training apart from planning: a Job writes a model into the shared volume with `hplsv train`;
# every plan pod loads it within a poll. Promote it with PUT /v1/models/default.
apiVersion: batch/v1
kind: Job
metadata: {name: hplsv-train-queue}
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      securityContext: {runAsNonRoot: true, runAsUser: 10001, fsGroup: 10001}
      containers:
        - name: train
          image: hplsv:latest
          args: ["train", "--config", "/srv/hplsv/models/queue-v8.toml", "--id", "queue-k8s-1"]
          resources:
            requests: {cpu: "2", memory: 2Gi}
          volumeMounts: [{name: models, mountPath: /srv/hplsv/models}]
      volumes:
        - name: models
          persistentVolumeClaim: {claimName: hplsv-models}

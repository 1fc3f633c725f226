# hplsv on Kubernetes: plan replicas behind a Service, one trainer, one shared models volume.
# The volume must be ReadWriteMany (NFS, CephFS, EFS, Filestore...): every pod reads it, the
# trainer and authorised writes (promote, delete, maps) write it. See docs/deploy.md.
#
# Before applying:
#   - push the image (docker build -t registry.example.com/hplsv:0.1.0 . && docker push …) and
#     put its name in every `image:` line below;
#   - create the admin token, which this file does not carry (a placeholder would pass the
#     server's length check):
#       kubectl create secret generic hplsv-admin --from-literal=token=$(openssl rand -hex 24)
apiVersion: v1
kind: PersistentVolumeClaim
metadata: {name: hplsv-models}
spec:
  accessModes: [ReadWriteMany]
  resources: {requests: {storage: 2Gi}}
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
          image: registry.example.com/hplsv:0.1.0  # your registry's copy
          command: ["sh", "-c", "[ -e /data/DEFAULT ] || cp -a /srv/hplsv/models/. /data/"]
          volumeMounts: [{name: models, mountPath: /data}]
      containers:
        - name: hplsv
          image: registry.example.com/hplsv:0.1.0  # your registry's copy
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
      initContainers:
        # the same seeding as the plan pods': the Job may start before any of them has run
        - name: seed-models
          image: registry.example.com/hplsv:0.1.0  # your registry's copy
          command: ["sh", "-c", "[ -e /data/DEFAULT ] || cp -a /srv/hplsv/models/. /data/"]
          volumeMounts: [{name: models, mountPath: /data}]
      containers:
        - name: train
          image: registry.example.com/hplsv:0.1.0  # your registry's copy
          # the recipe from the image, the model into the volume
          args: ["train", "--config", "/srv/hplsv/models/queue-v9.toml", "--id", "queue-k8s-1", "--out", "/data"]
          resources:
            requests: {cpu: "2", memory: 2Gi}
          volumeMounts: [{name: models, mountPath: /data}]
      volumes:
        - name: models
          persistentVolumeClaim: {claimName: hplsv-models}

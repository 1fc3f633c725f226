# hplsv on Kubernetes: plan replicas behind a Service, one trainer, one shared models volume.
# The volume must be ReadWriteMany (NFS, CephFS, EFS, Filestore...): every pod reads it, the
# trainer and authorised writes (promote, delete, maps) write it. See docs/deploy.md.
#
# Before applying:
#   - push the image and pin it by digest: every `image:` line below names
#     registry.example.com/hplsv:0.1.0@sha256:<digest>; put your registry and the digest your
#     push printed (`docker buildx imagetools inspect <image>` or `crane digest <image>` shows
#     it) there. The all-zero digest here pulls nothing, so a file applied unedited fails loudly;
#   - create the admin token, which this file does not carry (a placeholder would pass the
#     server's length check):
#       kubectl create secret generic hplsv-admin --from-literal=token=$(openssl rand -hex 24)
#
# Every pod meets the restricted Pod Security Standard (non-root, no privilege escalation, every
# capability dropped, the runtime's seccomp profile) with a read-only root filesystem; the
# server writes only into the models volume and /tmp (an emptyDir).
# `scripts/deploy-check.sh` validates this file against the Kubernetes schemas and those rules.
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
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      initContainers:
        # the first pod to start on an empty volume seeds it with the bundled models
        - name: seed-models
          image: registry.example.com/hplsv:0.1.0@sha256:0000000000000000000000000000000000000000000000000000000000000000  # your registry's copy, by digest
          command: ["sh", "-c", "[ -e /data/DEFAULT ] || cp -a /srv/hplsv/models/. /data/"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          resources:
            requests: {cpu: 100m, memory: 64Mi}
            limits: {cpu: 500m, memory: 256Mi}
          volumeMounts: [{name: models, mountPath: /data}]
      containers:
        - name: hplsv
          image: registry.example.com/hplsv:0.1.0@sha256:0000000000000000000000000000000000000000000000000000000000000000  # your registry's copy, by digest
          args: ["serve"]
          env:
            - {name: HPLSV_MAX_TRAINING_JOBS, value: "0"}
            - {name: HPLSV_MODELS_POLL_MS, value: "2000"}
            # one plan slot per core of the CPU limit (the downward API rounds up to whole
            # cores): without it the server counts the node's cores and overruns the memory limit
            - name: HPLSV_MAX_CONCURRENT_PLANS
              valueFrom: {resourceFieldRef: {containerName: hplsv, resource: limits.cpu, divisor: "1"}}
            - name: HPLSV_ADMIN_TOKEN
              valueFrom: {secretKeyRef: {name: hplsv-admin, key: token}}
          ports: [{containerPort: 8080, name: http}]
          # /readyz answers 503 while hplsv, the default planner, cannot run (no ONNX Runtime,
          # no default model) or the models volume is gone: such a pod takes no traffic
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
          # memory at 4 slots on 2048² maps (docs/operations.md): 4 × ~640 MiB (search context
          # and social table a plan) + 1 GiB navigation cache + 256 MiB cost-map cache + 256 MiB
          # admitted bodies + ~100 MiB models ≈ 4.2 GiB, under the 6 GiB limit. Raise the CPU
          # limit and the memory limit together (~640 MiB a core).
          resources:
            requests: {cpu: "2", memory: 3Gi}
            limits: {cpu: "4", memory: 6Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: models, mountPath: /srv/hplsv/models}
            - {name: tmp, mountPath: /tmp}
      volumes:
        - name: models
          persistentVolumeClaim: {claimName: hplsv-models}
        - name: tmp
          emptyDir: {sizeLimit: 256Mi}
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
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      initContainers:
        # the same seeding as the plan pods': the Job may start before any of them has run
        - name: seed-models
          image: registry.example.com/hplsv:0.1.0@sha256:0000000000000000000000000000000000000000000000000000000000000000  # your registry's copy, by digest
          command: ["sh", "-c", "[ -e /data/DEFAULT ] || cp -a /srv/hplsv/models/. /data/"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          resources:
            requests: {cpu: 100m, memory: 64Mi}
            limits: {cpu: 500m, memory: 256Mi}
          volumeMounts: [{name: models, mountPath: /data}]
      containers:
        - name: train
          image: registry.example.com/hplsv:0.1.0@sha256:0000000000000000000000000000000000000000000000000000000000000000  # your registry's copy, by digest
          # the recipe from the image, the model into the volume
          args: ["train", "--config", "/srv/hplsv/models/queue-v9.toml", "--id", "queue-k8s-1", "--out", "/data"]
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "2", memory: 4Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: models, mountPath: /data}
            - {name: tmp, mountPath: /tmp}
      volumes:
        - name: models
          persistentVolumeClaim: {claimName: hplsv-models}
        - name: tmp
          emptyDir: {sizeLimit: 256Mi}

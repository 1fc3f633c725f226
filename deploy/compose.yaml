# Two plan replicas and a trainer sharing one models directory, behind nginx on :8080.
#   HPLSV_ADMIN_TOKEN=$(openssl rand -hex 24) docker compose -f deploy/compose.yaml up --build
# Writes (training, promoting, deleting, storing maps) arrive through nginx, not from loopback,
# so every server needs the admin token. See docs/deploy.md.
x-hplsv: &hplsv
  build:
    context: ..
  image: hplsv:latest
  environment: &env
    HPLSV_ADMIN_TOKEN: ${HPLSV_ADMIN_TOKEN:?set HPLSV_ADMIN_TOKEN to a long random string}
    HPLSV_MODELS_POLL_MS: "2000"
  volumes:
    - models:/srv/hplsv/models
  restart: unless-stopped
  # two cores and two plan slots a replica; memory for two slots on 2048² maps (~640 MiB each)
  # plus the 1 GiB navigation cache, the caches and the models (docs/operations.md)
  cpus: 2
  mem_limit: 3g
  pids_limit: 512
  # as the restricted Kubernetes profile: no privilege, no capabilities, read-only root
  read_only: true
  tmpfs: [/tmp]
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]

services:
  planner-1:
    <<: *hplsv
    environment:
      <<: *env
      # plan replicas do not train: their CPU is for plans
      HPLSV_MAX_TRAINING_JOBS: "0"
      # one slot per core of `cpus` (the server would otherwise count the host's cores)
      HPLSV_MAX_CONCURRENT_PLANS: "2"
  planner-2:
    <<: *hplsv
    environment:
      <<: *env
      HPLSV_MAX_TRAINING_JOBS: "0"
      HPLSV_MAX_CONCURRENT_PLANS: "2"
  trainer:
    <<: *hplsv
    environment:
      <<: *env
      HPLSV_MAX_TRAINING_JOBS: "1"
      # its plan slots are few: it is not in the plan pool
      HPLSV_MAX_CONCURRENT_PLANS: "1"
      # and so its training need not give way to plans (or starve behind other containers)
      HPLSV_TRAINING_PRIORITY: normal
    mem_limit: 4g
  nginx:
    image: nginx:1.27-alpine
    depends_on: [planner-1, planner-2, trainer]
    ports:
      - "8080:8080"
    volumes:
      - ./nginx.conf:/etc/nginx/conf.d/default.conf:ro
    restart: unless-stopped
    cpus: 1
    mem_limit: 256m

volumes:
  models:

# syntax=docker/dockerfile:1
# hplsv: the server with the bundled models and ONNX Runtime, as a non-root user.
#   docker build -t hplsv .
#   docker run --rm -p 8080:8080 hplsv
# Three stages: the Rust build, ONNX Runtime's library from the PyPI wheel (what
# scripts/setup-ort.sh does on a workstation), and a slim runtime image.

FROM rust:1.95-bookworm AS build
WORKDIR /src
# dependencies first, so a source change does not refetch the registry
COPY Cargo.toml Cargo.lock ./
COPY server ./server
COPY benches ./benches
RUN cargo build --release --locked --bin hplsv

FROM python:3.11-slim-bookworm AS ort
WORKDIR /work
COPY scripts/setup-ort.sh ./scripts/setup-ort.sh
RUN ./scripts/setup-ort.sh

FROM debian:bookworm-slim
# libstdc++ for ONNX Runtime, curl for the health check
RUN apt-get update \
 && apt-get install -y --no-install-recommends libstdc++6 curl ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /srv/hplsv --shell /usr/sbin/nologin hplsv
WORKDIR /srv/hplsv
COPY --from=build /src/target/release/hplsv /usr/local/bin/hplsv
COPY --from=ort /work/.ort/libonnxruntime.so /usr/local/lib/hplsv/libonnxruntime.so
COPY frontend ./frontend
COPY examples ./examples
# the models directory is a volume: replicas share it (see docs/deploy.md); on first use of an
# empty named volume Docker copies the bundled models into it
COPY --chown=hplsv:hplsv models ./models
RUN mkdir -p ./models/maps && chown -R hplsv:hplsv ./models
ENV HPLSV_ADDR=0.0.0.0:8080 \
    HPLSV_MODELS_DIR=/srv/hplsv/models \
    HPLSV_FRONTEND_DIR=/srv/hplsv/frontend \
    ORT_DYLIB_PATH=/usr/local/lib/hplsv/libonnxruntime.so \
    HPLSV_LOG_FORMAT=json
USER hplsv
EXPOSE 8080
VOLUME ["/srv/hplsv/models"]
HEALTHCHECK --interval=10s --timeout=3s --start-period=20s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/readyz >/dev/null || exit 1
ENTRYPOINT ["hplsv"]
CMD ["serve"]

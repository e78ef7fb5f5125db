# syntax=docker/dockerfile:1
# Multi-stage build: compile in the Rust image, run from a slim Debian with a non-root user.
FROM rust:1.95-slim-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked --bin aeroelm

FROM debian:bookworm-slim
RUN useradd --system --uid 10001 --home-dir /app --create-home aeroelm
WORKDIR /app
COPY --from=build /src/target/release/aeroelm /usr/local/bin/aeroelm
COPY --chown=10001:10001 models /app/models
USER 10001
ENV AEROELM_ADDR=0.0.0.0:8080 AEROELM_MODELS=/app/models
VOLUME ["/app/models"]
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=3s --start-period=10s CMD ["aeroelm", "healthcheck"]
ENTRYPOINT ["aeroelm"]
CMD ["serve"]

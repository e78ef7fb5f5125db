# A local two-replica setup: PostgreSQL, two aeroelm replicas on it, nginx in front.
#   AEROELM_TOKEN=$(openssl rand -hex 16) docker compose -f deploy/compose/compose.yaml up --build
#   curl localhost:8080/health/ready
# Both replicas serve every request: models trained through one answer from the other,
# and jobs (Prefer: respond-async) are taken by whichever has a free worker.
name: aeroelm

x-aeroelm: &aeroelm
  build:
    context: ../..
  image: aeroelm:local
  read_only: true
  tmpfs:
    - /tmp
  environment:
    AEROELM_DATABASE_URL: postgres://aeroelm:aeroelm@postgres:5432/aeroelm
    AEROELM_TOKEN: ${AEROELM_TOKEN:?set AEROELM_TOKEN}
    AEROELM_DRAIN_SECONDS: "5"
    AEROELM_CORES: "1"
  depends_on:
    postgres:
      condition: service_healthy
  healthcheck:
    test: ["CMD", "aeroelm", "healthcheck"]
    interval: 10s
    timeout: 3s
    retries: 3
  stop_grace_period: 60s
  restart: unless-stopped

services:
  postgres:
    image: postgres:15
    environment:
      POSTGRES_USER: aeroelm
      POSTGRES_PASSWORD: aeroelm
      POSTGRES_DB: aeroelm
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U aeroelm -d aeroelm"]
      interval: 2s
      timeout: 3s
      retries: 30

  aeroelm-a:
    <<: *aeroelm
    hostname: aeroelm-a

  aeroelm-b:
    <<: *aeroelm
    hostname: aeroelm-b

  proxy:
    image: nginx:1.27
    ports:
      - "8080:8080"
    volumes:
      - ./nginx.conf:/etc/nginx/conf.d/default.conf:ro
    depends_on:
      - aeroelm-a
      - aeroelm-b

volumes:
  pgdata:

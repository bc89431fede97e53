# Scale-out configuration: PostgreSQL for the job table and metadata, Redis for the queue, one web
# service and any number of workers (docker compose up --scale worker=3). Files live in the shared
# "data" volume; workers on other machines need the same directory mounted (e.g. NFS).
x-ecofab-env: &ecofab-env
  # served to the network: users sign in and see only their own things (issue 23). The first start makes the
  # admin "admin" from ECOFAB_ADMIN_PASSWORD when it is set (else: docker compose exec web ecofab users add …)
  ECOFAB_MODE: accounts
  ECOFAB_ADMIN_PASSWORD: ${ECOFAB_ADMIN_PASSWORD:-}
  # behind a TLS proxy, session cookies should be HTTPS-only: ECOFAB_SECURE_COOKIES=1
  ECOFAB_SECURE_COOKIES: ${ECOFAB_SECURE_COOKIES:-0}
  ECOFAB_DATABASE_URL: postgresql://ecofab:ecofab@postgres:5432/ecofab
  ECOFAB_QUEUE_URL: redis://redis:6379/0
  ECOFAB_DATA_DIR: /data

services:
  web:
    build: .
    image: ecofab:latest
    command: ["ecofab", "serve", "--host", "0.0.0.0", "--port", "8000", "--workers", "0", "--web-workers", "2"]
    environment: *ecofab-env
    ports:
      - "8000:8000"
    volumes:
      - data:/data
    depends_on:
      postgres:
        condition: service_healthy
      redis:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/health', timeout=3)"]
      interval: 10s
      timeout: 5s
      retries: 5

  worker:
    image: ecofab:latest
    command: ["ecofab", "worker", "--processes", "2"]
    environment: *ecofab-env
    volumes:
      - data:/data
    # SIGINT lets a running job finish; SIGTERM would interrupt it (it is then re-queued)
    stop_signal: SIGINT
    stop_grace_period: 120s
    depends_on:
      web:
        condition: service_healthy

  redis:
    image: redis:7
    command: ["redis-server", "--appendonly", "yes"]
    volumes:
      - redis:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 10

  postgres:
    image: postgres:16
    environment:
      POSTGRES_USER: ecofab
      POSTGRES_PASSWORD: ecofab
      POSTGRES_DB: ecofab
    volumes:
      - postgres:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U ecofab -d ecofab"]
      interval: 5s
      timeout: 3s
      retries: 10

volumes:
  data:
  redis:
  postgres:

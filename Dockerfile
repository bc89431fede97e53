# ecofab image: one image for the web process and the workers (docker-compose.yml picks the command).
FROM node:20-bookworm-slim AS frontend
WORKDIR /src/frontend
COPY frontend/package.json frontend/package-lock.json frontend/.npmrc ./
RUN npm ci --no-audit --no-fund
COPY frontend/ ./
RUN npm run build

FROM python:3.11-slim-bookworm
# a container serves a network: accounts mode (users sign in; the first admin from ECOFAB_ADMIN_PASSWORD)
ENV PYTHONUNBUFFERED=1 ECOFAB_DATA_DIR=/data ECOFAB_FRONTEND_DIR=/app/frontend/dist ECOFAB_MODE=accounts
WORKDIR /app
COPY backend/pyproject.toml backend/constraints.txt backend/
COPY backend/ecofab backend/ecofab
RUN pip install --no-cache-dir -c backend/constraints.txt ./backend
COPY --from=frontend /src/frontend/dist frontend/dist
RUN useradd --create-home ecofab && mkdir -p /data && chown ecofab /data
USER ecofab
EXPOSE 8000
CMD ["ecofab", "serve", "--host", "0.0.0.0", "--port", "8000"]

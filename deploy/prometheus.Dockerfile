# The optional Prometheus of deploy/docker-compose.yml (profile "prometheus"): Debian's
# prometheus scraping the learner's /metrics with the dashboard's access token (a secret).
FROM debian:bookworm-slim
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends prometheus \
 && rm -rf /var/lib/apt/lists/*
COPY deploy/prometheus.yml /etc/prometheus/prometheus.yml
# Debian's package made the unprivileged user "prometheus"; the compose file mounts /prometheus
# (a tmpfs) and the token secret.
USER prometheus
ENTRYPOINT ["prometheus", "--config.file=/etc/prometheus/prometheus.yml", "--storage.tsdb.path=/prometheus"]

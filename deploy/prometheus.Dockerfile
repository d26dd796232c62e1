# The optional Prometheus of deploy/docker-compose.yml (profile "prometheus"): Debian's
# prometheus scraping the learner's /metrics with the dashboard's access token.
FROM debian:bookworm-slim
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends prometheus \
 && rm -rf /var/lib/apt/lists/*
COPY deploy/prometheus.yml /etc/prometheus/prometheus.yml
ENTRYPOINT ["sh", "-c", "printf %s \"$CFSNAV_DASHBOARD_TOKEN\" > /etc/prometheus/token && exec prometheus --config.file=/etc/prometheus/prometheus.yml --storage.tsdb.path=/prometheus"]

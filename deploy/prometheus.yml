# Prometheus scraping the cfsnav learner (deploy/docker-compose.yml, profile "prometheus",
# image deploy/prometheus.Dockerfile).
global:
  scrape_interval: 5s
scrape_configs:
  - job_name: cfsnav-learner
    authorization:
      credentials_file: /run/secrets/dashboard_token  # the dashboard's access token (a compose secret)
    static_configs:
      - targets: ["learner:8080"]

# One cmaps-server on one machine: docker compose -p cmaps -f deploy/compose.yaml up -d
# (docs/DEPLOY.md). Tokens are files under deploy/tokens/ (never committed; readable by
# uid 10001, the image's user); the collections live in the named volume cmaps-data.
services:
  cmaps-server:
    image: cmaps:0.1.0
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    command:
      - --flagfile=/etc/cmaps/server.flags
      - --token_file=/run/secrets/cmaps_write_token
      - --read_token_file=/run/secrets/cmaps_read_token
    ports:
      - "127.0.0.1:50051:50051"
    volumes:
      - cmaps-data:/data
    secrets:
      - cmaps_write_token
      - cmaps_read_token
    # Longer than the server's drain (--grace_seconds=10 in deploy/server.flags):
    # SIGKILL must never cut a drain short.
    stop_signal: SIGTERM
    stop_grace_period: 20s
    restart: unless-stopped
    read_only: true
    security_opt:
      - no-new-privileges:true
    cap_drop:
      - ALL
secrets:
  cmaps_write_token:
    file: ./tokens/write.token
  cmaps_read_token:
    file: ./tokens/read.token
volumes:
  cmaps-data: {}

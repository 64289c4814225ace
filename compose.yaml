# A headless 2 v 2 match of this agent against rcssserver3d 0.7.3, in containers:
#   podman build -t rcssserver3d:0.7.3 .                                 # the server (Dockerfile)
#   podman build -t nao3d:latest -f docker/agent.Dockerfile .            # the agent
#   podman-compose up --abort-on-container-exit --exit-code-from match   # (docker compose: the same)
#   podman-compose down
# The match service waits for the server's monitor port, runs `nao3d match` (two teams of this
# agent, one process, one thread per player; kick-off through the trainer), prints the score and
# its JSON result as the last line and exits; --abort-on-container-exit then stops the server.
# Host networking: the agents reach the server on 127.0.0.1 without a container DNS (podman's CNI
# setup here has no dnsname plugin) and both services work the same under docker compose. Other
# ports: NAO3D_AGENT_PORT / NAO3D_MONITOR_PORT; match length: NAO3D_SECONDS, NAO3D_PLAYERS.
name: nao3d-match

services:
  rcssserver3d:
    image: rcssserver3d:0.7.3  # short names: podman finds localhost/..., docker its own
    network_mode: host
    environment:
      SYNC: "1"  # the teams send (syn): the server waits for all of them every cycle
      AGENT_PORT: "${NAO3D_AGENT_PORT:-3100}"
      MONITOR_PORT: "${NAO3D_MONITOR_PORT:-3200}"

  match:
    image: nao3d:latest
    network_mode: host
    depends_on:
      - rcssserver3d
    environment:
      AGENT_PORT: "${NAO3D_AGENT_PORT:-3100}"
      MONITOR_PORT: "${NAO3D_MONITOR_PORT:-3200}"
      MATCH_PLAYERS: "${NAO3D_PLAYERS:-2}"
      MATCH_SECONDS: "${NAO3D_SECONDS:-60}"
    # wait up to 60 s for the server's monitor port, then play (exec: nao3d gets tini's signals)
    entrypoint: ["/usr/bin/tini", "--", "bash", "-c"]
    command:
      - >-
        for i in $$(seq 120); do (: </dev/tcp/127.0.0.1/$$MONITOR_PORT) 2>/dev/null && break; sleep 0.5; done;
        exec nao3d match --players "$$MATCH_PLAYERS" --seconds "$$MATCH_SECONDS"
        --server "127.0.0.1:$$AGENT_PORT" --monitor-port "$$MONITOR_PORT" --json

#!/bin/sh
# Start rcssserver3d headless with the project's settings, written after the install into the
# user copies in ~/.simspark (the server prefers them to the installed scripts, which `make
# install` rewrites):
#   spark.rb:        $serverMultiThreadedMode = false, $threadedAgentControl = false (with the
#                    stock threading a monitor connection crashed it under Ruby 3.1, see
#                    tests/fixtures/rcssserver3d-0.7.3/README.txt); SYNC=1: $agentSyncMode = true
#   rcssserver3d.rb: SYNC=1: $enableRealTimeMode = false
# Ports: AGENT_PORT (default 3100) and MONITOR_PORT (default 3200), on all interfaces.
# Runs under tini (PID 1), which forwards SIGTERM to this script. The server itself stops cleanly
# only on SIGINT (its Ruby interpreter catches SIGTERM and never acts on it), so this script stays
# its parent and turns SIGTERM into SIGINT.
set -eu

prefix=${RCSS_PREFIX:-/opt/rcssserver3d}
dot=$HOME/.simspark
mkdir -p "$dot"
cp "$prefix/share/simspark/spark.rb" "$dot/spark.rb"
cp "$prefix/share/rcssserver3d/rcssserver3d.rb" "$dot/rcssserver3d.rb"

set_var() {  # set_var FILE NAME VALUE: replace the assignment `$NAME = ...` (it must exist)
    grep -q "^\$$2 *=" "$1" || { echo "rcss-entrypoint: no \$$2 in $1" >&2; exit 1; }
    sed -i -e "s/^\\\$$2 *=.*/\$$2 = $3/" "$1"
}

set_var "$dot/spark.rb" serverMultiThreadedMode false
set_var "$dot/spark.rb" threadedAgentControl false
if [ "${SYNC:-0}" = "1" ]; then
    set_var "$dot/spark.rb" agentSyncMode true
    set_var "$dot/rcssserver3d.rb" enableRealTimeMode false
    mode="sync mode"
else
    set_var "$dot/spark.rb" agentSyncMode false
    set_var "$dot/rcssserver3d.rb" enableRealTimeMode true
    mode="real-time mode"
fi
agent_port=${AGENT_PORT:-3100}
monitor_port=${MONITOR_PORT:-3200}
echo "rcss-entrypoint: rcssserver3d in $mode, agents on 0.0.0.0:$agent_port, monitors on 0.0.0.0:$monitor_port"
cd "$dot"
"$prefix/bin/rcssserver3d" --agent-port "$agent_port" --server-port "$monitor_port" "$@" &
pid=$!
trap 'kill -INT "$pid" 2>/dev/null' TERM INT
status=0
wait "$pid" || status=$?
if kill -0 "$pid" 2>/dev/null; then  # woken by the trap: wait for the server to finish
    status=0
    wait "$pid" || status=$?
fi
echo "rcss-entrypoint: rcssserver3d exited with $status"
exit "$status"

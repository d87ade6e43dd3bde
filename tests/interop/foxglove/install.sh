#!/bin/sh
# Installs the pinned Foxglove WebSocket client (@foxglove/ws-protocol and the `ws` package it
# runs on under Node.js, exact versions in package-lock.json) into node_modules/ here. Runs
# `npm ci` only when node_modules is missing or older than the lock file, so calling it again is free.
set -eu
cd "$(dirname "$0")"
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules ]; then
  npm ci --no-audit --no-fund
  touch node_modules
fi

#!/usr/bin/env bash
# stage0_mirror.sh DATA NAME SEED: stage0_seen.sh with the weight net left-right symmetric
EXTRA=',"sw_mirror":true' exec bash "$(dirname "$0")/stage0_seen.sh" "$@"

#!/usr/bin/env bash
# Check render_mode="human" on a headless Debian machine: install Xvfb (root), run the slow
# test that opens a PyBullet GUI on a virtual display, steps a SnakeGoal episode and closes it.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v Xvfb >/dev/null; then
    apt-get update -qq && apt-get install -y -qq xvfb
fi
.venv/bin/pytest -q -m slow tests/test_render.py -k human

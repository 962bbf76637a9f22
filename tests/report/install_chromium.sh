#!/usr/bin/env bash
# Install Debian's chromium and chromium-driver when they are missing (as root), for the
# headless-browser test of the calibration report (tests/report/test_report_in_browser.py).
# The test's session fixture runs this, as tests/workflow/test_slurm_cluster.py runs
# tests/slurm/start_local_slurm.sh for slurm-wlm and munge: `make test` installs what is missing.
# Exit 0 when both are present afterwards; 2 = not root and missing; 3 = apt failed.
set -euo pipefail
if command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1; then
    echo "install_chromium: chromium and chromedriver already installed"
    exit 0
fi
[[ "$(id -u)" -eq 0 ]] || { echo "install_chromium: FAILED: chromium/chromedriver missing and not root" >&2; exit 2; }
echo "install_chromium: installing chromium and chromium-driver (apt) ..."
export DEBIAN_FRONTEND=noninteractive
if ! apt-get install -y chromium chromium-driver >/dev/null 2>&1; then
    apt-get update >/dev/null 2>&1 || true
    apt-get install -y chromium chromium-driver >/dev/null 2>&1 \
        || { echo "install_chromium: FAILED: apt-get install chromium chromium-driver" >&2; exit 3; }
fi
command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1 \
    || { echo "install_chromium: FAILED: installed, but chromium or chromedriver is not on PATH" >&2; exit 3; }
echo "install_chromium: installed"

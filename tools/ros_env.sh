#!/usr/bin/env bash
# Run a command inside the project's ROS 2 environment: the .venv (ROS 2 Jazzy from PyPI wheels)
# plus the colcon install/ of msg_defs and this package. DDS stays on this machine unless the
# caller has set ROS_AUTOMATIC_DISCOVERY_RANGE on purpose; `transmission-sim run` picks its own
# ROS_DOMAIN_ID per run.  Usage: tools/ros_env.sh COMMAND [ARGS...]
set -e
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
export VIRTUAL_ENV="$venv"
export PATH="$venv/bin:$root/install/transmission_sim/lib/transmission_sim:$PATH"
export AMENT_PREFIX_PATH="$venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export CMAKE_PREFIX_PATH="$venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
# One BLAS / OpenMP thread per process: every matrix here is small, and OpenBLAS's idle worker
# threads busy-wait after each call, taking the other core from sweep workers and ROS nodes
# (perf of one seed-003 sweep task: 27 % of its samples in blas_thread_server; 0.82 -> 1.52 M
# substeps per CPU second with one thread).
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
export MKL_NUM_THREADS="${MKL_NUM_THREADS:-1}"
# numba's cache=True keys a kernel on its own file only; the kernels inline force laws from
# model/elements/*.py, so the cache directory is keyed on the whole model/ source: an edit
# anywhere there gives a fresh cache instead of a stale compiled kernel.
model_key=$(cat "$root"/transmission_sim/model/*.py "$root"/transmission_sim/model/elements/*.py 2>/dev/null | sha1sum | cut -c1-12)
export NUMBA_CACHE_DIR="${NUMBA_CACHE_DIR:-$root/build/numba_cache/$model_key}"
if [ -f "$root/install/setup.sh" ]; then
  # colcon's setup scripts read unset variables; relax -u-like strictness only here
  COLCON_CURRENT_PREFIX="$root/install" . "$root/install/setup.sh"
fi
# The source tree first on the path: the installed commands (colcon --symlink-install imports them
# through build/transmission_sim/transmission_sim, a symlink) and pytest then import the same
# files, and numba, which keys its cache on the source path, compiles once for both.
export PYTHONPATH="$root${PYTHONPATH:+:$PYTHONPATH}"
exec "$@"

# vibroBed locations (sourced by etc/bashrc and bin/ scripts; no side effects
# but these exports).  Override any of them in the environment.
: "${VIBROBED_DIR:=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd -P)}"
: "${VIBROBED_CACHE:=${XDG_CACHE_HOME:-$HOME/.cache}/vibrobed}"
: "${VIBROBED_SDK_DIR:=$VIBROBED_CACHE/OpenFOAM-v1912}"
: "${VIBROBED_VENV:=$VIBROBED_CACHE/venv}"
export VIBROBED_DIR VIBROBED_CACHE VIBROBED_SDK_DIR VIBROBED_VENV

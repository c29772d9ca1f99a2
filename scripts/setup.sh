#!/usr/bin/env bash
# Installs the Debian 12 system packages gaitmap needs. Idempotent: when every package is
# already installed it returns at once, without touching apt.
#
#   bash scripts/setup.sh                  # the default groups (see DEFAULT_GROUPS)
#   bash scripts/setup.sh --with GROUP     # also a named optional group (repeatable)
#   bash scripts/setup.sh --with mujoco3   # also MuJoCo >= 3 from PyPI, the second engine
#   bash scripts/setup.sh --list           # print the groups and their packages
#
# Runs as root, or through sudo when not root and sudo exists. The Rust toolchain is not
# installed here (Debian 12's cargo is too old for edition 2024): it must be on PATH already.
set -euo pipefail

# Package groups. To add one (e.g. `report`: chromium, or `slurm`: slurm-wlm munge), add
# an entry here and either list it in DEFAULT_GROUPS or request it with `--with NAME`.
declare -A GROUP_PACKAGES=(
    # C compiler for the shim (cc crate) and the usual build tools.
    [build]="build-essential pkg-config"
    # MuJoCo 2.2 headers + library. The FFI bindings are checked in, so a build needs no
    # libclang.
    [mujoco]="libmujoco-dev"
    # libclang for bindgen, to make the bindings afresh: scripts/check-bindings (in the
    # test command) and scripts/regenerate-bindings (libclang-dev pulls in clang's
    # builtin headers, so the clang binary itself is not needed).
    [bindgen]="libclang-dev"
    # mujoco-simulate, MuJoCo's own viewer (optional, for looking at models/robot*.xml).
    [viewer]="libmujoco-samples"
    # venv for scripts/check-mujoco3 (installs MuJoCo >= 3 from PyPI).
    [python]="python3 python3-venv"
    # The second engine: the PyPI wheel of MuJoCo >= 3 (library and headers) in the venv
    # target/mujoco3-venv, which scripts/mujoco3 builds against (installed after the
    # system packages, by scripts/check-mujoco3).
    [mujoco3]="python3 python3-venv"
    # A one-node Slurm cluster for scripts/test-slurm.
    [slurm]="slurm-wlm munge"
    # Headless Chromium for scripts/check-report.
    [report]="chromium"
    # gaitmap render and the report's robot pictures and gait videos: OpenGL without a
    # display or GPU (EGL with Mesa's software rasteriser; Xvfb + GLX as the fallback),
    # and ffmpeg to encode WebM/MP4.
    [render]="libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libglx-mesa0 libx11-6 xvfb ffmpeg"
)
DEFAULT_GROUPS=(build mujoco viewer python render)

usage() {
    sed -n '2,11s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"
}

groups=("${DEFAULT_GROUPS[@]}")
while [[ $# -gt 0 ]]; do
    case "$1" in
        --with)
            [[ $# -ge 2 ]] || { echo "setup.sh: --with needs a group name" >&2; exit 2; }
            groups+=("$2")
            shift 2
            ;;
        --with=*)
            groups+=("${1#--with=}")
            shift
            ;;
        --list)
            for g in "${!GROUP_PACKAGES[@]}"; do
                echo "$g: ${GROUP_PACKAGES[$g]}"
            done | sort
            echo "default: ${DEFAULT_GROUPS[*]}"
            exit 0
            ;;
        -h|--help)
            usage
            exit 0
            ;;
        *)
            echo "setup.sh: unknown argument '$1'" >&2
            usage >&2
            exit 2
            ;;
    esac
done

packages=()
for g in "${groups[@]}"; do
    if [[ -z "${GROUP_PACKAGES[$g]+set}" ]]; then
        echo "setup.sh: unknown package group '$g' (known: ${!GROUP_PACKAGES[*]})" >&2
        exit 2
    fi
    read -r -a pkgs <<<"${GROUP_PACKAGES[$g]}"
    packages+=("${pkgs[@]}")
done

# Packages not yet installed ("ii" in dpkg's status).
missing=()
for p in "${packages[@]}"; do
    status="$(dpkg-query -W -f='${db:Status-Abbrev}' "$p" 2>/dev/null || true)"
    if [[ "$status" != ii* ]]; then
        missing+=("$p")
    fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
    echo "setup.sh: system packages already installed (${groups[*]})"
else
    if [[ "$(id -u)" -eq 0 ]]; then
        as_root=()
    elif command -v sudo >/dev/null 2>&1; then
        as_root=(sudo)
    else
        echo "setup.sh: need root (or sudo) to install: ${missing[*]}" >&2
        exit 1
    fi
    echo "setup.sh: installing ${missing[*]}"
    "${as_root[@]}" apt-get update
    "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive \
        apt-get install -y --no-install-recommends "${missing[@]}"
fi

if ! command -v cargo >/dev/null 2>&1; then
    echo "setup.sh: warning: cargo not found on PATH; gaitmap needs a Rust toolchain with edition 2024 (Rust >= 1.85), e.g. from rustup" >&2
fi

for g in "${groups[@]}"; do
    if [[ "$g" == mujoco3 ]]; then
        echo "setup.sh: the second engine (MuJoCo >= 3 from PyPI) into target/mujoco3-venv"
        bash "$(dirname "${BASH_SOURCE[0]}")/check-mujoco3"
    fi
done

# Sourced by the scripts that install Debian packages. apt_install TAG PACKAGE... installs those of
# the packages not yet installed, as root or through sudo, after apt-get update (a fresh machine
# knows no packages until it has run once); nothing when all are installed. Returns 1 with the
# reason when it cannot install.
apt_install() {
  local tag=$1 p sudo=""
  shift
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "$tag: root or sudo is needed to install ${missing[*]}" >&2; return 1; }
    sudo=sudo
  fi
  echo "$tag: installing ${missing[*]}"
  $sudo apt-get update -qq || return 1
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

#!/bin/sh
# run_hidden.sh HIDE CMD...: run CMD with an empty environment (env -i) in a private mount
# namespace (unshare -m; needs root or CAP_SYS_ADMIN) where every Python installation is hidden:
# a tmpfs over each directory of HIDE (colon-separated: the build's Python installation and
# virtual environment) and over the usual system locations, and /dev/null bound over the
# system's libpython and python3 executables.
# Exit status: CMD's, or 97 when a mount cannot be made (test `unshare -m true` first).
hide="$1"
shift
exec unshare -m --propagation private sh -c '
  hide="$1"; shift
  IFS=:
  for d in $hide /usr/lib/python3 /usr/lib/python3.11 /usr/local/lib/python3.11 /root/.local/lib; do
    [ -d "$d" ] && { mount -t tmpfs none "$d" || exit 97; }
  done
  unset IFS
  for f in /usr/lib/x86_64-linux-gnu/libpython3* /usr/local/lib/libpython3* /usr/bin/python3* \
           /usr/local/bin/python3*; do
    [ -f "$f" ] && { mount --bind /dev/null "$f" || exit 97; }
  done
  exec env -i "$@"' run_hidden "$hide" "$@"

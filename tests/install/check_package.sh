#!/usr/bin/env bash
# check_package.sh BUILD_DIR OUT: CPack builds lfc's .deb from BUILD_DIR; its control file
# depends on the shared libraries the programs link (Fast DDS, yaml-cpp, spdlog: from
# dpkg-shlibdeps, not written by hand), marks /etc/lfc/*.yaml as conffiles, has the postinst that
# creates the lfc user, and the package holds the programs, the configuration, the data and the
# unit where check_install.sh expects them.
set -uo pipefail
build=$1 out=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"
(cd "$out" && cpack --config "$build/CPackConfig.cmake" -B "$out" > "$out/cpack.log" 2>&1) ||
  { tail -30 "$out/cpack.log" >&2; fail "cpack"; }
deb=$(ls "$out"/lfc_*.deb 2>/dev/null | head -1)
[ -n "$deb" ] || fail "no lfc_*.deb in $out ($(ls "$out"))"
echo "built $(basename "$deb") ($(du -h "$deb" | cut -f1))"
info=$(dpkg-deb -I "$deb") || fail "dpkg-deb -I"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libfastrtps libyaml-cpp libspdlog libc6; do
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib"
done
conffiles=$(dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles) || fail "no conffiles"
grep -qx /etc/lfc/lfcd.yaml <<<"$conffiles" || fail "/etc/lfc/lfcd.yaml is not a conffile"
dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./postinst | grep -q "systemd-sysusers lfc.conf" || fail "postinst does not create the user"
contents=$(dpkg-deb -c "$deb")
for f in ./usr/bin/lfcd ./etc/lfc/lfcd.yaml ./usr/share/lfc/sim-scenarios/experiment_arc_sil.yaml \
         ./usr/lib/systemd/system/lfcd.service ./usr/lib/sysusers.d/lfc.conf; do
  grep -q " $f\$" <<<"$contents" || fail "the package lacks $f"
done
echo "package: depends, conffiles, postinst and contents as expected"

#!/usr/bin/env bash
# The .deb as a user gets it: built by cpack from the build tree, its control fields and contents
# checked, unpacked into a scratch root, and the unpacked duet run headless on the demo session
# against a private JACK server (dummy backend), with LV2_PATH and DUET_RESOURCES unset, so that
# it must find the unpacked plugins and resources beside itself.
#
# Two stages, two ctest tests: `package` builds, checks and unpacks it (no JACK), `play` runs the
# unpacked duet (it opens Duet's plugins under their default client names: tests/CMakeLists.txt).
#
# usage: deb_test.sh package|play CPACK BUILD_DIR WORK_DIR VERSION LV2_INSTALL_DIR
set -euo pipefail

usage="usage: $0 package|play CPACK BUILD_DIR WORK_DIR VERSION LV2_INSTALL_DIR"
[ $# -eq 6 ] || { echo "$usage" >&2; exit 2; }
stage=$1
cpack=$2
build=$3
work=$4
version=$5
lv2_dir=$6
case "$stage" in package | play) ;; *) { echo "$usage" >&2; exit 2; } ;; esac

fail() {
    printf 'FAIL: %s\n' "$*" >&2
    exit 1
}
step() { printf '==> %s\n' "$*"; }

jack_pid=""
jack_name="duet-pkg-$$"
cleanup() {
    if [ -n "$jack_pid" ]; then
        kill "$jack_pid" 2>/dev/null || true
        wait "$jack_pid" 2>/dev/null || true
    fi
}
trap cleanup EXIT

root="$work/root"

# Builds the package, checks its fields and contents, and unpacks it into $root.
package() {
    rm -rf "$work"
    mkdir -p "$work/out"

    step "cpack -G DEB"
    (cd "$build" && "$cpack" -G DEB -B "$work/out") >"$work/cpack.log" 2>&1 ||
        { cat "$work/cpack.log" >&2; fail "cpack failed"; }
    debs=("$work"/out/duet_*.deb)
    if [ ${#debs[@]} -ne 1 ] || [ ! -f "${debs[0]}" ]; then
        fail "expected one duet_*.deb in $work/out"
    fi
    deb=${debs[0]}
    arch=$(dpkg --print-architecture)
    [ "$(basename "$deb")" = "duet_${version}_${arch}.deb" ] ||
        fail "the package is named $(basename "$deb"), not duet_${version}_${arch}.deb"

    step "control fields"
    field() { dpkg-deb -f "$deb" "$1"; }
    [ "$(field Package)" = duet ] || fail "Package is '$(field Package)'"
    [ "$(field Version)" = "$version" ] || fail "Version is '$(field Version)', not $version"
    [ "$(field Section)" = sound ] || fail "Section is '$(field Section)'"
    [ "$(field Architecture)" = "$arch" ] || fail "Architecture is '$(field Architecture)'"
    depends=$(field Depends)
    printf 'Depends: %s\n' "$depends"
    # Package names in a Depends line are separated by ", " and followed by a version or the end.
    has_package() { printf ', %s,' "$1" | grep -Eq ", $2( \\([^)]*\\))?,"; }
    has_package "$depends" jackd2 || fail "Depends does not name jackd2"
    has_package "$depends" libc6 || fail "Depends has no libc6: dpkg-shlibdeps did not run"
    has_package "$(field Recommends)" fluid-soundfont-gm || fail "Recommends does not name fluid-soundfont-gm"
    # The application and its plugins do not need LibTorch (about 500 MB): training is duet-train's.
    if printf '%s' "$depends" | grep -Eq '(^|, )libtorch'; then
        fail "duet depends on LibTorch: $depends"
    fi

    # With training built, duet-train is its own package, and the only one that needs LibTorch.
    if [ -x "$build/bin/duet-train" ]; then
        step "the duet-train package"
        train_deb="$work/out/duet-train_${version}_${arch}.deb"
        [ -f "$train_deb" ] || fail "no $(basename "$train_deb") in $work/out: $(ls "$work/out")"
        [ "$(dpkg-deb -f "$train_deb" Package)" = duet-train ] ||
            fail "Package is '$(dpkg-deb -f "$train_deb" Package)'"
        train_depends=$(dpkg-deb -f "$train_deb" Depends)
        printf 'duet-train Depends: %s\n' "$train_depends"
        printf '%s' "$train_depends" | grep -Eq '(^|, )libtorch' ||
            fail "duet-train does not depend on LibTorch: $train_depends"
        # Its files (not folders): the program and its copyright notice.
        dpkg-deb -c "$train_deb" | awk '$1 !~ /^d/ {print $NF}' | sed 's|^\./|/|' | sort \
            >"$work/train-files.txt"
        expected=$(printf '%s\n' /usr/bin/duet-train /usr/share/doc/duet-train/copyright)
        [ "$(cat "$work/train-files.txt")" = "$expected" ] ||
            fail "duet-train holds $(tr '\n' ' ' <"$work/train-files.txt"), not $(echo $expected)"
    fi

    step "contents"
    dpkg-deb -c "$deb" | awk '{print $NF}' | sed 's|^\./|/|' >"$work/contents.txt"
    printf '%s files and folders\n' "$(wc -l <"$work/contents.txt")"
    for path in \
        /usr/bin/duet /usr/bin/duet-cli /usr/bin/duet-ursim \
        "/usr/$lv2_dir/accompanist.lv2/manifest.ttl" "/usr/$lv2_dir/meter.lv2/manifest.ttl" \
        "/usr/$lv2_dir/robot.lv2/manifest.ttl" \
        /usr/share/duet/melodies/ode_to_joy.mid /usr/share/duet/models/chord-lstm.duetlstm \
        /usr/share/duet/robot/ur5.urdf /usr/share/applications/duet.desktop \
        /usr/share/icons/hicolor/scalable/apps/duet.svg /usr/share/doc/duet/copyright; do
        grep -qxF "$path" "$work/contents.txt" || fail "the package has no $path"
    done
    ! grep -qxF /usr/bin/duet-train "$work/contents.txt" || fail "the duet package holds duet-train"
    outside=$(grep -v -e '^/$' -e '^/usr/' -e '^/usr$' "$work/contents.txt" || true)
    [ -z "$outside" ] || fail "files outside /usr: $outside"

    step "unpack into a scratch root"
    dpkg-deb -x "$deb" "$root"

    if command -v desktop-file-validate >/dev/null; then
        desktop-file-validate "$root/usr/share/applications/duet.desktop" ||
            fail "desktop-file-validate rejects duet.desktop"
    else
        echo "desktop-file-validate not found (desktop-file-utils): desktop entry not validated"
    fi

    # Nothing installed may lead back into the build tree: no run path in any program or plugin.
    for binary in "$root"/usr/bin/* "$root/usr/$lv2_dir"/*.lv2/*.so; do
        if readelf -d "$binary" | grep -Eq '\((RPATH|RUNPATH)\)'; then
            fail "$binary has a run path: $(readelf -d "$binary" | grep -E 'RPATH|RUNPATH')"
        fi
    done
}

# Runs the unpacked duet: headless on the demo session, then its window.
play() {
    [ -x "$root/usr/bin/duet" ] || fail "no unpacked package in $root: run the package stage first"

    step "private JACK server $jack_name"
    JACK_NO_AUDIO_RESERVATION=1 DBUS_SESSION_BUS_ADDRESS=disabled: \
        jackd -n "$jack_name" -d dummy -r 48000 -p 256 >"$work/jackd.log" 2>&1 &
    jack_pid=$!
    jack_wait -w -s "$jack_name" -t 20 >"$work/jack_wait.log" 2>&1 ||
        { cat "$work/jack_wait.log" "$work/jackd.log" >&2; fail "jackd '$jack_name' did not come up"; }

    step "the unpacked duet plays the demo"
    take="$work/take"
    status=0
    (cd "$work" && env -u LV2_PATH -u DUET_RESOURCES -u DUET_MODEL \
        "$root/usr/bin/duet" --headless --demo --server "$jack_name" --no-start-server \
        --seconds 20 --take "$take") >"$work/duet.log" 2>&1 || status=$?
    cat "$work/duet.log"
    [ "$status" -eq 0 ] || fail "duet exited with status $status"
    [ -s "$take/take.mid" ] || fail "no $take/take.mid"
    [ -s "$take/take.json" ] || fail "no $take/take.json"

    # Where it found things: the plugins from the scratch root's LV2 folder, ahead of lilv's default
    # path, and the demo melody from the scratch root's share/duet.
    grep -qF "lv2: plugins from LV2 path '$root/usr/$lv2_dir:" "$work/duet.log" ||
        fail "duet did not search $root/usr/$lv2_dir first for its plugins"
    grep -qF "$root/usr/share/duet/melodies/ode_to_joy.mid" "$work/duet.log" ||
        fail "duet did not play the melody from $root/usr/share/duet"
    for plugin in "Duet Accompanist" "Duet Robot" "Duet Meter"; do
        grep -qF "plugin: $plugin" "$work/duet.log" || fail "duet did not open $plugin"
    done
    # The accompanist (from the unpacked bundle, with its model) played chords to the melody.
    count() {
        grep -Eo "\"$1\": *[0-9]+" "$take/take.json" | head -1 | grep -Eo '[0-9]+$' || echo 0
}
melody_notes=$(count melody_notes)
chord_notes=$(count chord_notes)
printf 'take: %s melody notes, %s chord notes\n' "$melody_notes" "$chord_notes"
[ "$melody_notes" -gt 0 ] || fail "the take has no melody notes"
[ "$chord_notes" -gt 0 ] || fail "the take has no chord notes"

# With the window built in, the unpacked duet also opens its window (offscreen) and draws it.
if "$root/usr/bin/duet" --help | grep -q -- '--screenshot'; then
    step "the unpacked duet's window"
    shot="$work/window.png"
    status=0
    (cd "$work" && env -u LV2_PATH -u DUET_RESOURCES QT_QPA_PLATFORM=offscreen \
        "$root/usr/bin/duet" --demo --server "$jack_name" --no-start-server --seconds 4 \
        --screenshot "$shot") >"$work/window.log" 2>&1 || status=$?
    [ "$status" -eq 0 ] || { cat "$work/window.log"; fail "duet's window exited with status $status"; }
    [ -s "$shot" ] || fail "no screenshot $shot"
    echo "window: $(wc -c <"$shot") bytes of PNG"
fi

}

"$stage"
step "ok"

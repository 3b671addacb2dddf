#!/usr/bin/env bash
# The crates as crates.io would serve them: every package (the five libraries and the
# `ilumina` command) packaged, `cargo test` run inside each unpacked tarball (each built from
# its packaged files only, against the other tarballs), and a new crate that depends on the
# tarballs only (.ci/user-crate) built and run.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
crates=(ilumina-lighting-math ilumina-mesh ilumina-scene ilumina-shading-cpu ilumina-shading-gpu ilumina)
version=$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -1)
# No tarball of an earlier run is unpacked below.
rm -rf target/package
packages=()
for crate in "${crates[@]}"; do packages+=(-p "$crate"); done
# Not cargo's own verification: it builds each package with the package's default profile,
# that is every dependency once more, for nothing the tarballs' tests below do not build
# (each tarball's library and tests, against the other tarballs): from an empty target it
# took 12.9 minutes of a 2-core machine.
cargo package -j2 --allow-dirty --no-verify "${packages[@]}"

# A workspace of the unpacked tarballs, each dependency on another resolved to its unpacked
# copy ([patch.crates-io], as if published), with the repository's lock file and build
# profiles, so the dependencies' builds are the main workspace's.
work=target/package-check
rm -rf "$work"
mkdir -p "$work"
for crate in "${crates[@]}"; do
    tar -xzf "target/package/$crate-$version.crate" -C "$work"
done
cp -r .ci/user-crate "$work/user"
# A tarball's files carry one fixed time: without a fresh one, cargo would take a test built
# from the last run's tarball (same path, same time) for up to date.
find "$work" -type f -exec touch {} +
{
    echo '[workspace]'
    echo 'resolver = "2"'
    printf 'members = ['
    for crate in "${crates[@]}"; do printf '"%s-%s", ' "$crate" "$version"; done
    echo '"user"]'
    echo
    echo '[patch.crates-io]'
    for crate in "${crates[@]}"; do echo "$crate = { path = \"$crate-$version\" }"; done
    echo
    sed -n '/^\[profile/,$p' Cargo.toml
} >"$work/Cargo.toml"
cp Cargo.lock "$work/Cargo.lock"
rm -rf target/package/*.crate target/package/ilumina*/

echo "== cargo test inside each unpacked tarball"
for crate in "${crates[@]}"; do
    echo "-- $crate"
    (cd "$work/$crate-$version" && CARGO_TARGET_DIR="$root/target" cargo test -j2 -q)
done

echo "== a new crate on the tarballs: the lesson's red cube from code"
(cd "$work/user" && CARGO_TARGET_DIR="$root/target" cargo run -j2 -q)
test -s "$work/user/red_cube.png"

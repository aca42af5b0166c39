#!/usr/bin/env bash
# Builds the libFuzzer targets in fuzz/ with clang and runs each for SECONDS (default 20):
# the SOAP and Digest parsers seeded from the shared ONVIF fixtures, the VAPIX and ISAPI
# parsers from fuzz/corpus/vapix and fuzz/corpus/isapi (their tests' recorded bodies), the API
# request path from fuzz/corpus/api_request (with fuzz/api_request.dict), snapshot decoding and
# tag detection from the AprilTag photos and fuzz/corpus/snapshot. Exits non-zero if any target finds a crash.
set -euo pipefail
secs="${1:-20}"
if ! [[ "$secs" =~ ^[0-9]+$ ]] || [ "$secs" -lt 1 ]; then
  echo "usage: scripts/fuzz.sh [SECONDS]   (SECONDS per target, default 20)" >&2
  exit 2
fi
root="$(cd "$(dirname "$0")/.." && pwd)"
shared="${PTZCOV_SHARED_DIR:-$root/../shared}"
build="${PTZCOV_FUZZ_BUILD_DIR:-$root/build-fuzz}"

source "$root/scripts/ccache.sh"
cmake -S "$root/fuzz" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "${ccache_args[@]}" >/dev/null
cmake --build "$build" -j2
ccache_report

# Seeds: every recorded SOAP reply, and challenge/credential headers covering each branch.
seeds="$build/seeds"
rm -rf "$seeds"
mkdir -p "$seeds/soap" "$seeds/digest"
for f in "$shared"/fixtures/onvif/agsh-onvif/* "$shared"/fixtures/onvif/bosch-flexidome-5100i/*.xml; do
  case "$f" in *SOURCE.txt) continue ;; esac
  cp "$f" "$seeds/soap/$(basename "$(dirname "$f")")-$(basename "$f")"
done
i=0
while IFS= read -r line; do
  printf '%s' "$line" >"$seeds/digest/seed$i"
  i=$((i + 1))
done <<'SEEDS'
Digest realm="http-auth@example.org", qop="auth, auth-int", algorithm=SHA-256, nonce="7ypf/xlj9XXwfDPEoM4URrv/xwf94BcCAzFZH4GiTo0v", opaque="FQhe/qaU925kfnzjCev0ciny7QMkPqMAFRtzCUYo5tdS"
Digest realm="testrealm@host.com", qop="auth,auth-int", nonce="dcd98b7102dd2f0e8b11d0f600bfb0c093", opaque="5ccc069c403ebaf9f0171e9517f40e41"
Basic realm="cam", Negotiate abc+/==, Digest realm="a \"q\" \\ r",nonce=xyz,stale=TRUE,algorithm=MD5-sess
Digest username="Mufasa", realm="testrealm@host.com", nonce="dcd98b7102dd2f0e8b11d0f600bfb0c093", uri="/dir/index.html", qop=auth, nc=00000001, cnonce="0a4f113b", response="6629fae49393a05397450978507c4ef1", opaque="5ccc069c403ebaf9f0171e9517f40e41"
SEEDS

status=0
for target in fuzz_soap_response fuzz_digest_challenge fuzz_vapix_response \
  fuzz_isapi_response fuzz_api_request fuzz_snapshot_detect; do
  extra=()
  max_len=65536
  case "$target" in
    fuzz_soap_response) seed="$seeds/soap" ;;
    fuzz_digest_challenge) seed="$seeds/digest" ;;
    fuzz_vapix_response) seed="$root/fuzz/corpus/vapix" ;;
    fuzz_isapi_response) seed="$root/fuzz/corpus/isapi" ;;  # the recorded ISAPI bodies
    fuzz_api_request)
      seed="$root/fuzz/corpus/api_request"
      extra=(-dict="$root/fuzz/api_request.dict")
      ;;
    fuzz_snapshot_detect)
      # Real photos of tags and a small rendered snapshot; long enough inputs for whole JPEGs.
      seed="$seeds/snapshot"
      mkdir -p "$seed"
      cp "$shared"/fixtures/apriltag/AprilRobotics-apriltag/*.jpg "$root"/fuzz/corpus/snapshot/* "$seed/"
      max_len=262144
      ;;
  esac
  corpus="$build/corpus/$target"
  mkdir -p "$corpus" "$build/crashes"
  echo "== $target for ${secs}s"
  if ! "$build/$target" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
      -print_final_stats=1 -artifact_prefix="$build/crashes/$target-" "${extra[@]}" "$corpus" \
      "$seed" 2>"$build/$target.log"; then
    echo "!! $target failed; see $build/$target.log and $build/crashes/" >&2
    tail -n 40 "$build/$target.log" >&2
    status=1
  else
    grep -E '^stat::number_of_executed_units|^#[0-9]+.*DONE' "$build/$target.log" | tail -n 2 || true
  fi
done
exit "$status"

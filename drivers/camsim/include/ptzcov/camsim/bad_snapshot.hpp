// Bad snapshots for fault injection ("snapshot" in faults.hpp): what cameras really send when a
// transfer is cut, a sensor glitches, a session expired or a firmware misbehaves, always as 200.
#pragma once

#include <cstdint>
#include <string>

#include "ptzcov/camsim/faults.hpp"

namespace ptzcov::camsim {

struct SnapshotBody {
  std::string content_type;
  std::string bytes;
};

inline constexpr int kHugeSide = 9000;            // above any sane decoder's limit on a side
inline constexpr std::uint32_t kCorruptSeed = 9;  // the same garbage on every request

// Whether `fault`'s answer is made from the current view's JPEG (html and huge are not).
bool uses_view(SnapshotFault fault) noexcept;

// The snapshot URI's answer under `fault`; `jpeg` is the current view (kNone serves it as is).
SnapshotBody snapshot_body(SnapshotFault fault, std::string jpeg);

// The first half of the bytes: the scan is cut and the end-of-image marker is gone.
std::string truncate_jpeg(std::string jpeg);
// Same length and markers, but every entropy-coded byte after the (single) SOS header replaced by
// seeded garbage that forms no marker; 0xFF pairs (stuffing, restarts) and the EOI are kept.
// Throws std::invalid_argument when `jpeg` has no SOS segment.
std::string corrupt_jpeg(std::string jpeg, std::uint32_t seed = kCorruptSeed);
// A valid kHugeSide x kHugeSide uniform grey PNG (small, it compresses well); built once, on
// the first call, which takes a second or more.
const std::string& huge_png();

}  // namespace ptzcov::camsim

// printable(): text from outside (a camera's fault reason, an HTTP reason phrase, an exception's
// message) made safe to store, stream and log.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace ptzcov::drivers {

// Camera-provided text is bounded to this many bytes wherever it is kept (last_error, the state,
// the stream, the log): enough for any real fault reason, far from the 200 KB a camera may send.
inline constexpr std::size_t kMaxPrintableBytes = 512;

// Control characters (newlines included: a journald line must not be forged) and bytes that are
// not UTF-8 become \n, \t, \r or \xNN; valid UTF-8 is kept. Longer results are cut at a character
// boundary to at most `max_bytes`, ending in "... (N more bytes)".
std::string printable(std::string_view text, std::size_t max_bytes = kMaxPrintableBytes);

}  // namespace ptzcov::drivers

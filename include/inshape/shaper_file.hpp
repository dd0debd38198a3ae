// inshape/shaper_file.hpp - shapers saved as JSON (`inshape design ... --json`), read back as the
// `@FILE` shaper spec (spec.hpp). Part of inshape::io.
//
// The file is one JSON object with "amplitudes" and "times" (equal-length arrays of numbers) and
// "times_unit": "s" (seconds, used as they are) or "periods" (multiples of the undamped period of
// the mode the shaper is applied to, so the shaper retunes to it). Other keys are ignored: the
// whole `design --json` report is a valid file.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>

#include "inshape/export.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

// `source` names the text in error messages (a file name). Throws std::invalid_argument naming
// the key that is missing or wrong.
INSHAPE_API Shaper shaper_from_json(std::string_view json_text, const Mode& mode, std::string_view source = "shaper JSON");
INSHAPE_API Shaper load_shaper_file(const std::string& path, const Mode& mode);
// A shaper from CSV text: one impulse a line, `amplitude,time` (time in seconds), an optional
// header line `amplitude,time`, blank lines and `#` comments skipped; a UTF-8 byte-order mark and
// CRLF line ends are accepted. Errors name `source` and the line.
INSHAPE_API Shaper shaper_from_csv(std::string_view csv_text, std::string_view source = "shaper CSV");
// A shaper file in either form: JSON when the first non-blank character is '{', else CSV.
// shaper_from_text is the same for text already read (stdin, or a FIFO that can be read only once).
INSHAPE_API Shaper read_shaper_file(const std::string& path, const Mode& mode);
INSHAPE_API Shaper shaper_from_text(std::string_view text, const Mode& mode, std::string_view source);
// The whole file as text (throws std::invalid_argument naming the path when it cannot be read, is
// a directory, or is larger than kMaxShaperFileBytes).
INSHAPE_API std::string read_shaper_file_text(const std::string& path);

// A shaper file is a few kB (a design spec or a `design --json` report a few tens); 16 MiB bounds
// what is read into memory, so an endless source (`@/dev/zero`, a FIFO that never closes on a log)
// or a file named by mistake is refused after at most that much, not read until memory runs out.
inline constexpr std::size_t kMaxShaperFileBytes = std::size_t{16} << 20;
// And at most this many impulses (issue 27): reporting on a shaper costs O(impulses^2) (the
// insensitivity scan's steps grow with the duration), 100 000 took 4 min; 10 000 take about 2.5 s.
// Designs have at most 40 and the real-time filter 64 taps. More is refused naming the count.
inline constexpr std::size_t kMaxShaperFileImpulses = 10000;
// The stream to its end, read by chunks: throws std::invalid_argument "SOURCE: larger than 16 MiB,
// not WHAT" as soon as more than max_bytes arrive, "SOURCE: cannot read ..." on a read error.
// For stdin and the other text files of the front ends (design specs).
INSHAPE_API std::string read_text_bounded(std::istream& in, std::string_view source, std::string_view what = "a shaper file",
                                          std::size_t max_bytes = kMaxShaperFileBytes);
// The same for a named file: a regular file larger than max_bytes is refused from its size,
// without reading it; a directory or a file that cannot be opened is refused naming the path.
INSHAPE_API std::string read_text_file_bounded(const std::string& path, std::string_view source,
                                               std::string_view what = "a shaper file",
                                               std::size_t max_bytes = kMaxShaperFileBytes);
// The mode a JSON shaper file records (`design --json` writes "frequency_hz" and "damping"), or
// nothing (CSV, no such key, unreadable). For analysing the shaper at its own design mode, and
// warning when it is applied to another one with "times_unit": "s" (its times do not retune).
struct RecordedMode {
  Mode mode;
  bool times_in_seconds = true;
};
INSHAPE_API std::optional<RecordedMode> recorded_mode(const std::string& path);
INSHAPE_API std::optional<RecordedMode> recorded_mode_from_text(std::string_view text);

// The file form of a shaper: {"amplitudes": [...], "times": [...], "times_unit": "s"}.
INSHAPE_API std::string shaper_to_json(const Shaper& shaper);

}  // namespace inshape

// Reading input files and writing output files, the same way for every format: errors
// name the file, and every output goes by one rule (write_file_atomically): a file is
// replaced atomically (written beside it, then renamed), so a reader never sees half a
// file and a failed write leaves the old one; a symbolic link is followed to the file it
// leads to; a character device or a FIFO is written to, never replaced.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace teamtune::base {

// The largest input file read unless its reader gives a bound of its own (a policy file
// has one): far beyond any file teamtune writes, refused before it is read.
inline constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{1} << 30;

// The whole of `path`; `what` names the kind of file in errors ("the weights file").
// A missing, unreadable or non-regular file, or one larger than `max_bytes`, throws
// std::invalid_argument naming it.
std::string read_text_file(const std::filesystem::path& path, std::string_view what,
                           std::uintmax_t max_bytes = kMaxInputBytes);

// `path` parsed as JSON. A syntax error names the byte and the key it was found under;
// where the text there is NaN or Infinity, it says that JSON has no such numbers, and
// where the text ends first, that.
nlohmann::json read_json_file(const std::filesystem::path& path, std::string_view what,
                              std::uintmax_t max_bytes = kMaxInputBytes);
// The same for text that came from elsewhere (`source` names it, e.g. "x.db: trial 3:
// matches.stats_json"). Every parse of JSON teamtune did not just make goes through
// here: besides syntax, it refuses a NUL byte, a key given twice in one object and
// nesting deeper than 100 levels, all as std::invalid_argument.
nlohmann::json parse_json_text(std::string_view text, std::string_view source);
// The same, keeping the members in the order of the text (output that shows them).
nlohmann::ordered_json parse_ordered_json_text(std::string_view text, std::string_view source);

// Writes `text` to the output `path` by the rule of every output (docs/RELIABILITY.md):
// - a new name or a regular file: `text` goes to FILE.tmp beside it, renamed onto it;
// - a symbolic link: the same for the file it finally leads to, and the link stays; a
//   link to nothing (dangling, or a loop) is refused;
// - a character device (/dev/null, /dev/stdout, a terminal) or a FIFO: written to
//   directly, never replaced (a FIFO waits for its reader, as for any program);
// - a directory, a block device (a disk: never written), a socket: refused.
// @throws std::invalid_argument naming the file for what is refused or cannot be
// created, base::Failure when writing fails (a full disk): the old file is kept.
void write_file_atomically(const std::filesystem::path& path, std::string_view text);
// Whether write_file_atomically could write `path` now (by the same rule; for a file, its
// temporary can be created): long work checks its outputs first.
// @throws std::invalid_argument naming `what`.
void check_writable(const std::filesystem::path& path, std::string_view what);

// A file a command reads, and what it is to the command ("given as --db").
struct InputFile {
  std::filesystem::path path;
  std::string role;
};
// Refuses an output that is one of the command's inputs, before anything is written: the
// output would replace it. Files are compared by identity (device and inode), so another
// name for the same file (a link, ./x, ../dir/x) is caught too; a trial database counts
// with its write-ahead log and shared-memory files.
// @throws std::invalid_argument naming `output_option`, the file and the input it is.
void check_output_is_not_input(const std::filesystem::path& output, std::string_view output_option,
                               const std::vector<InputFile>& inputs);
// The database at `path`, named by `option`, as inputs: the file, its -wal and its -shm
// (beside the file a symbolic link leads to, where SQLite keeps them).
std::vector<InputFile> database_inputs(const std::filesystem::path& path, std::string_view option);

// An output file of a command and its option ("-o", "--curve").
struct OutputFile {
  std::filesystem::path path;
  std::string option;
};
// The one check of a command's files, before any work is done: every output against every
// input (check_output_is_not_input) and against every other output, by identity where
// both exist and by name otherwise. Outputs not given (an empty path) are left out, and
// so are character devices (/dev/null, /dev/stdout), which hold nothing to lose.
// @throws std::invalid_argument naming both options and the path.
void check_command_files(const std::vector<OutputFile>& outputs, const std::vector<InputFile>& inputs);

}  // namespace teamtune::base

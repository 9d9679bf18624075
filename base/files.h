// Reading input files and writing output files, the same way for every format: errors
// name the file, and an output file is replaced atomically (written beside it, then
// renamed), so a reader never sees half a file and a failed write leaves the old one.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace teamtune::base {

// The whole of `path`; `what` names the kind of file in errors ("the weights file").
// A missing, unreadable or non-regular file throws std::invalid_argument naming it.
std::string read_text_file(const std::filesystem::path& path, std::string_view what);

// `path` parsed as JSON. A syntax error names the byte and the key it was found under;
// where the text there is NaN or Infinity, it says that JSON has no such numbers, and
// where the text ends first, that.
nlohmann::json read_json_file(const std::filesystem::path& path, std::string_view what);
// The same for text that came from elsewhere (`source` names it, e.g. "x.db: trial 3:
// matches.stats_json"). Every parse of JSON teamtune did not just make goes through
// here: besides syntax, it refuses a NUL byte, a key given twice in one object and
// nesting deeper than 100 levels, all as std::invalid_argument.
nlohmann::json parse_json_text(std::string_view text, std::string_view source);
// The same, keeping the members in the order of the text (output that shows them).
nlohmann::ordered_json parse_ordered_json_text(std::string_view text, std::string_view source);

// Writes `text` to `path`.tmp and renames it onto `path`.
void write_file_atomically(const std::filesystem::path& path, std::string_view text);
// Whether write_file_atomically could write `path` now (its temporary can be created):
// long work checks its outputs first. @throws std::invalid_argument naming `what`.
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
// The database at `path`, named by `option`, as inputs: the file, its -wal and its -shm.
std::vector<InputFile> database_inputs(const std::filesystem::path& path, std::string_view option);

}  // namespace teamtune::base

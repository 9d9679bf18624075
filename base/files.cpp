#include "base/files.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/field_error.h"
#include "base/text.h"

namespace teamtune::base {
namespace {

// The key path (e.g. weights.ours_defence.possession) at `end` in JSON text: so that a
// syntax error, like a NaN where a number should be, is named by its key as well as by
// its byte offset.
std::string key_path_at(std::string_view text, std::size_t end) {
  std::vector<std::string> objects;  // keys of the enclosing objects
  std::string key;                   // the last key seen in the innermost object
  std::string string;
  bool in_string = false;
  bool escaped = false;
  for (std::size_t i = 0; i < std::min(end, text.size()); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      } else {
        string += c;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      string.clear();
    } else if (c == ':') {
      key = string;
    } else if (c == '{') {
      objects.push_back(key);
      key.clear();
    } else if (c == '}') {
      if (!objects.empty()) objects.pop_back();
      key.clear();
    } else if (c == ',') {
      key.clear();
    }
  }
  std::string path;
  for (const std::string& k : objects) {
    if (!k.empty()) path += (path.empty() ? "" : ".") + k;
  }
  if (!key.empty()) path += (path.empty() ? "" : ".") + key;
  return path;
}

// Whether the word at byte `at` (where the parser gave up) spells a number JSON cannot
// hold: NaN, nan, Infinity, -inf, ...
bool non_finite_number_at(std::string_view text, std::size_t at) {
  const auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  std::size_t begin = std::min(at, text.size());
  while (begin > 0 && letter(text[begin - 1])) --begin;
  std::size_t end = begin;
  while (end < text.size() && letter(text[end])) ++end;
  std::string word(text.substr(begin, end - begin));
  std::transform(word.begin(), word.end(), word.begin(),
                 [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; });
  return word == "nan" || word == "inf" || word == "infinity";
}

// Deeper documents are refused: no teamtune format nests beyond ten levels, and the
// library's recursive copies and comparisons of a value would overflow the stack on a
// hostile file of some 100 000 levels.
constexpr std::size_t kMaxJsonDepth = 100;

// The checks nlohmann's parser leaves to its caller, made in a pass of its own before the
// document is built: the nesting depth, and keys given twice in one object (the library
// keeps the last, silently). A SAX pass, not the library's parser callback: with a
// callback, version 3.11 searches the enclosing array at the end of every object, so an
// array of n objects took time in n^2 (a kick policy of 1 M nodes: 161 s).
class ParseGuard : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit ParseGuard(std::string_view source) : source_(source) {}

  bool null() override { return true; }
  bool boolean(bool /*value*/) override { return true; }
  bool number_integer(number_integer_t /*value*/) override { return true; }
  bool number_unsigned(number_unsigned_t /*value*/) override { return true; }
  bool number_float(number_float_t /*value*/, const string_t& /*text*/) override { return true; }
  bool string(string_t& /*value*/) override { return true; }
  bool binary(binary_t& /*value*/) override { return true; }
  bool start_object(std::size_t /*elements*/) override { return open(); }
  bool start_array(std::size_t /*elements*/) override { return open(); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& key) override {
    Open& object = open_.back();
    object.key = key;
    if (!object.keys.insert(object.key).second) {
      throw std::invalid_argument(prefix() + "the key is given twice in one object");
    }
    return true;
  }
  // the parser's own errors, thrown as the library throws them when it builds a document
  [[noreturn]] bool parse_error(std::size_t /*position*/, const std::string& /*last_token*/,
                                const nlohmann::detail::exception& error) override {
    if (const auto* syntax = dynamic_cast<const nlohmann::json::parse_error*>(&error)) throw *syntax;
    if (const auto* range = dynamic_cast<const nlohmann::json::out_of_range*>(&error)) throw *range;
    throw std::invalid_argument(std::string(source_) + ": not valid JSON (" + error.what() + ")");
  }

 private:
  struct Open {
    std::set<std::string> keys;
    std::string key;  // the last key (empty in an array)
  };

  bool open() {
    if (open_.size() >= kMaxJsonDepth) {
      throw std::invalid_argument(prefix() + "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    open_.push_back({});
    return true;
  }
  bool close() {
    open_.pop_back();
    return true;
  }

  // "<source>: <dotted key>: "
  std::string prefix() const {
    std::string path;
    for (const Open& object : open_) {
      if (!object.key.empty()) path += (path.empty() ? "" : ".") + object.key;
    }
    return std::string(source_) + ": " + (path.empty() ? "" : shortened(path, 200) + ": ");
  }

  std::string_view source_;
  std::vector<Open> open_;
};

template <class Json>
Json parse_guarded(std::string_view text, std::string_view source) {
  // the library's lexer takes a NUL byte for the end of the text, and would ignore what follows
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
    const std::string key = key_path_at(text, nul);
    throw std::invalid_argument(std::string(source) + ": " + (key.empty() ? "" : shortened(key, 200) + ": ") +
                                "not valid JSON (byte " + std::to_string(nul + 1) + ": a NUL byte)");
  }
  try {
    ParseGuard guard(source);
    nlohmann::json::sax_parse(text, &guard);
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::string key = key_path_at(text, e.byte);
    std::string message = std::string(source) + ": " + (key.empty() ? "" : shortened(key, 200) + ": ") +
                          "not valid JSON (byte " + std::to_string(e.byte);
    if (e.byte > text.size()) {
      message += text.empty() ? ": there is no text" : ": the text ends before the document does";
    } else if (non_finite_number_at(text, e.byte - 1)) {
      message += "; numbers must be finite, JSON has no NaN or Infinity";
    }
    throw std::invalid_argument(message + ")");
  } catch (const nlohmann::json::out_of_range& e) {
    // the one other error of the parser: a number beyond a double's range, e.g. 1e999
    const std::string what = e.what();
    const std::size_t quote = what.find('\'');
    const std::string number = quote == std::string::npos ? what : what.substr(quote + 1, what.rfind('\'') - quote - 1);
    throw std::invalid_argument(std::string(source) + ": the number " + shortened(number, 40) +
                                " is beyond the range of a double (about 1.8e308)");
  }
}

bool is_character_device(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_character_file(path, error);
}

// Where an output goes, by the one rule of write_file_atomically.
struct OutputTarget {
  std::filesystem::path path;  // the file written: `path`, or the file its links lead to
  bool direct = false;         // a character device or a FIFO: written to, never replaced
};

OutputTarget output_target(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const auto refuse = [&](const std::string& why) {
    return std::invalid_argument(path.string() + ": cannot write the output there: " + why);
  };
  std::error_code error;
  const bool link = fs::is_symlink(fs::symlink_status(path, error));
  // what open() would reach: through links, /dev/stdout's to a pipe included
  std::error_code followed;
  const fs::file_status status = fs::status(path, followed);
  if (link && !fs::exists(status)) {
    throw refuse(followed.value() == ELOOP ? "a symbolic link that loops"
                                           : "a symbolic link to a file that does not exist (" +
                                                 shortened(fs::read_symlink(path, error).string(), 100) +
                                                 "); give the file itself");
  }
  switch (status.type()) {
    case fs::file_type::not_found:
      return {path, false};
    case fs::file_type::regular: {
      // a link's target is replaced where it is, and the link stays
      const fs::path target = link ? fs::canonical(path, error) : path;
      if (error) throw refuse("cannot follow its symbolic link (" + error.message() + ")");
      return {target, false};
    }
    case fs::file_type::character:
    case fs::file_type::fifo:
      return {path, true};
    case fs::file_type::directory:
      throw refuse("it is a directory");
    case fs::file_type::block:
      throw refuse("a block device (a disk), which teamtune never writes");
    default:
      throw refuse("not a regular file, a character device or a FIFO");
  }
}

}  // namespace

std::string read_text_file(const std::filesystem::path& path, std::string_view what, std::uintmax_t max_bytes) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw std::invalid_argument(path.string() + ": cannot read " + std::string(what) + " from it: " +
                                (std::filesystem::is_directory(status) ? "it is a directory" : "it is not a regular file"));
  }
  if (const std::uintmax_t size = std::filesystem::file_size(path, error); !error && size > max_bytes) {
    throw std::invalid_argument(path.string() + ": " + std::to_string(size) + " bytes, more than " + std::string(what) +
                                " can be (at most " + std::to_string(max_bytes) + " bytes); not read");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path.string() + ": cannot open " + std::string(what));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::invalid_argument(path.string() + ": cannot read " + std::string(what));
  return text;
}

nlohmann::json parse_json_text(std::string_view text, std::string_view source) {
  return parse_guarded<nlohmann::json>(text, source);
}

nlohmann::ordered_json parse_ordered_json_text(std::string_view text, std::string_view source) {
  return parse_guarded<nlohmann::ordered_json>(text, source);
}

nlohmann::json read_json_file(const std::filesystem::path& path, std::string_view what, std::uintmax_t max_bytes) {
  return parse_json_text(read_text_file(path, what, max_bytes), path.string());
}

void check_writable(const std::filesystem::path& path, std::string_view what) {
  const OutputTarget target = output_target(path);
  if (target.direct) {
    if (::access(target.path.c_str(), W_OK) != 0) {
      throw std::invalid_argument(path.string() + ": cannot write the " + std::string(what) + " (" +
                                  std::strerror(errno) + ")");
    }
    return;
  }
  std::filesystem::path probe_path = target.path;
  probe_path += ".tmp";
  std::ofstream probe(probe_path, std::ios::app);
  if (!probe) {
    throw std::invalid_argument(path.string() + ": cannot write the " + std::string(what) +
                                " (is the directory there and writable?)");
  }
  probe.close();
  std::error_code ignored;
  std::filesystem::remove(probe_path, ignored);
}

void check_output_is_not_input(const std::filesystem::path& output, std::string_view output_option,
                               const std::vector<InputFile>& inputs) {
  if (output.empty() || is_character_device(output)) return;
  for (const InputFile& input : inputs) {
    if (input.path.empty()) continue;  // an input the command was not given
    // by identity where both exist; otherwise by name (a database's -wal may be absent now
    // and come back)
    std::error_code error;
    const bool both_exist = std::filesystem::exists(output, error) && std::filesystem::exists(input.path, error);
    const bool same = both_exist ? std::filesystem::equivalent(output, input.path, error)
                                 : std::filesystem::weakly_canonical(output, error) ==
                                       std::filesystem::weakly_canonical(input.path, error);
    if (same && !error) {
      throw std::invalid_argument(std::string(output_option) + " = '" + output.string() + "': the same file as " +
                                  input.path.string() + " (" + input.role + "): writing it would replace that file; "
                                  "choose another output file");
    }
  }
}

std::vector<InputFile> database_inputs(const std::filesystem::path& path, std::string_view option) {
  // SQLite keeps the -wal and -shm beside the file a link leads to
  std::error_code error;
  std::filesystem::path file = std::filesystem::is_symlink(path, error) ? std::filesystem::canonical(path, error) : path;
  if (error) file = path;
  std::filesystem::path wal = file;
  wal += "-wal";
  std::filesystem::path shm = file;
  shm += "-shm";
  return {{path, "given as " + std::string(option)},
          {wal, "the write-ahead log of " + std::string(option)},
          {shm, "the shared-memory index of " + std::string(option)}};
}

void check_command_files(const std::vector<OutputFile>& outputs, const std::vector<InputFile>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].path.empty()) continue;
    check_output_is_not_input(outputs[i].path, outputs[i].option, inputs);
    std::vector<InputFile> earlier;
    for (std::size_t j = 0; j < i; ++j) earlier.push_back({outputs[j].path, "given as " + outputs[j].option});
    check_output_is_not_input(outputs[i].path, outputs[i].option, earlier);
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  const OutputTarget target = output_target(path);
  if (target.direct) {
    // a device or a FIFO: renaming a file onto it would replace it (as root, /dev/null)
    std::ofstream out(target.path, std::ios::binary);
    if (!out) throw std::invalid_argument(path.string() + ": cannot write it (" + std::strerror(errno) + ")");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out.flush()) throw Failure(path.string() + ": writing failed (" + std::strerror(errno) + ")");
    return;
  }
  std::filesystem::path temporary = target.path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::invalid_argument(path.string() + ": cannot write the file (is the directory there and writable?)");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out.flush()) {
      const int cause = errno;
      out.close();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw Failure(path.string() + ": writing failed (" + std::strerror(cause) + "); the old file is kept");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, target.path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::invalid_argument(path.string() + ": cannot move the finished file into place (" + error.message() + ")");
  }
}

}  // namespace teamtune::base

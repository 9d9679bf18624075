#include "base/files.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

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

// The checks nlohmann's parser leaves to its caller, made while it parses: the nesting
// depth, and keys given twice in one object (the library keeps the last, silently).
class ParseGuard {
 public:
  explicit ParseGuard(std::string_view source) : source_(source) {}

  template <class Json>
  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, Json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (open_.size() >= kMaxJsonDepth) {
          throw std::invalid_argument(prefix() + "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        }
        open_.push_back({});
        break;
      case Event::object_end:
      case Event::array_end:
        open_.pop_back();
        break;
      case Event::key: {
        Open& object = open_.back();
        object.key = parsed.template get<std::string>();
        if (!object.keys.insert(object.key).second) {
          throw std::invalid_argument(prefix() + "the key is given twice in one object");
        }
        break;
      }
      case Event::value:
        break;
    }
    return true;
  }

 private:
  struct Open {
    std::set<std::string> keys;
    std::string key;  // the last key (empty in an array)
  };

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
    return Json::parse(text, ParseGuard(source));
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

}  // namespace

std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw std::invalid_argument(path.string() + ": cannot read " + std::string(what) + " from it: " +
                                (std::filesystem::is_directory(status) ? "it is a directory" : "it is not a regular file"));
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

nlohmann::json read_json_file(const std::filesystem::path& path, std::string_view what) {
  return parse_json_text(read_text_file(path, what), path.string());
}

void check_writable(const std::filesystem::path& path, std::string_view what) {
  std::filesystem::path probe_path = path;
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
  std::filesystem::path wal = path;
  wal += "-wal";
  std::filesystem::path shm = path;
  shm += "-shm";
  return {{path, "given as " + std::string(option)},
          {wal, "the write-ahead log of " + std::string(option)},
          {shm, "the shared-memory index of " + std::string(option)}};
}

void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::invalid_argument(path.string() + ": cannot write the file (is the directory there and writable?)");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out.flush()) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::invalid_argument(path.string() + ": writing failed (disk full?)");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::invalid_argument(path.string() + ": cannot move the finished file into place (" + error.message() + ")");
  }
}

}  // namespace teamtune::base

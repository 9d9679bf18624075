// The one shape of a bad-input message: "<source>: <key> = <value>: <reason>", so every
// file format and flag names the file, the field and the value at fault the same way.
// Values are shortened (base/text.h): a message stays one readable line whatever the
// input holds. The exception is std::invalid_argument, which the command line turns
// into one line on stderr and exit status 2.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

namespace teamtune::base {

// Work that could not be done for a reason outside the code — matches that failed, a
// search whose every trial failed — rather than bad input (std::invalid_argument) or a
// bug (any other exception). The command line prints it as one line, exit status 1.
class Failure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<source>: <key> = <value>: <reason>" (an empty source or key is left out).
std::invalid_argument field_error(std::string_view source, std::string_view key, std::string_view value,
                                  std::string_view reason);
// "<source>: <key>: <reason>", for a field that is missing or has no single value.
std::invalid_argument field_error(std::string_view source, std::string_view key, std::string_view reason);

// Refuses a name teamtune stores and prints (a run name, a validation label) unless it is
// UTF-8 text without control characters (base::is_plain_text), quoting it escaped.
// @throws std::invalid_argument "<flag> = \"<escaped>\": a <what> must be UTF-8 text ...".
void check_plain_name(std::string_view flag, std::string_view name, std::string_view what);

// A JSON value as it is quoted in messages: its compact text, shortened.
std::string shown_json(const nlohmann::json& value);
// A number as it is quoted in messages: exactly (base::exact_text).
std::string shown_number(double value);

}  // namespace teamtune::base
